// The one status type every fallible call returns. Steady-state code never throws; it returns a
// Status and, where a reason helps the caller, writes it into a fixed-size Message.
#pragma once

#include <cstdarg>
#include <cstdio>

#include "moccd/capacity.hpp"

namespace moccd {

enum class Status {
  kOk = 0,
  kEndOfStream,      // a source has no more frames
  kTimeout,          // nothing arrived in time
  kMissing,          // an expected input (file, frame, camera) is absent
  kInvalidArgument,  // the caller passed something out of range
  kIoError,          // the operating system refused a read, write or ioctl
  kFormatError,      // a file or buffer does not have the expected layout
  kDegenerate,       // the geometry or the numerics have no meaningful answer here
  kNotConverged,     // an iterative method stopped without meeting its criterion
  kUnsupported,      // a device or file asks for something this build cannot do
  kDeviceLost,       // a device disappeared (ENODEV)
};

const char* status_name(Status status);

inline bool ok(Status status) { return status == Status::kOk; }

// A bounded, heap-free text for the reason behind a Status.
class Message {
 public:
  Message() { text_[0] = '\0'; }
  const char* c_str() const { return text_; }
  bool empty() const { return text_[0] == '\0'; }
  void clear() { text_[0] = '\0'; }
  __attribute__((format(printf, 2, 3))) void set(const char* format, ...) {
    va_list args;
    va_start(args, format);
    std::vsnprintf(text_, sizeof text_, format, args);
    va_end(args);
  }

 private:
  char text_[capacity::kMaxMessageLength];
};

}  // namespace moccd
