#include "moccd/status.hpp"

namespace moccd {

const char* status_name(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kEndOfStream: return "end of stream";
    case Status::kTimeout: return "timeout";
    case Status::kMissing: return "missing";
    case Status::kInvalidArgument: return "invalid argument";
    case Status::kIoError: return "I/O error";
    case Status::kFormatError: return "format error";
    case Status::kDegenerate: return "degenerate";
    case Status::kNotConverged: return "not converged";
    case Status::kUnsupported: return "unsupported";
    case Status::kDeviceLost: return "device lost";
  }
  return "unknown status";
}

}  // namespace moccd
