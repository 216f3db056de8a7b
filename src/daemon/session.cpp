#include "daemon/session.hpp"

#include <time.h>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>

namespace moccd {
namespace daemon {

Status next_session(const char* state_file, std::uint64_t& session, Message& error) {
  timespec now;
  clock_gettime(CLOCK_REALTIME, &now);
  session = static_cast<std::uint64_t>(now.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(now.tv_nsec);
  if (state_file == nullptr || state_file[0] == '\0') return Status::kOk;

  std::uint64_t last = 0;
  if (FILE* f = std::fopen(state_file, "r")) {
    char text[32] = {};
    const bool read_ok = std::fgets(text, sizeof text, f) != nullptr &&
                         std::sscanf(text, "%" SCNu64, &last) == 1;
    std::fclose(f);
    if (!read_ok) {
      error.set("session file %s: not a number", state_file);
      return Status::kFormatError;
    }
  } else if (errno != ENOENT) {
    error.set("session file %s: %s", state_file, std::strerror(errno));
    return Status::kIoError;
  }
  if (session <= last) session = last + 1;

  // Written to a temporary file and renamed, so a crash leaves the old or the new number.
  char tmp[600];
  std::snprintf(tmp, sizeof tmp, "%s.tmp", state_file);
  FILE* f = std::fopen(tmp, "w");
  if (f == nullptr || std::fprintf(f, "%" PRIu64 "\n", session) < 0 || std::fflush(f) != 0 ||
      std::fclose(f) != 0 || std::rename(tmp, state_file) != 0) {
    error.set("session file %s: cannot write: %s", state_file, std::strerror(errno));
    return Status::kIoError;
  }
  return Status::kOk;
}

}  // namespace daemon
}  // namespace moccd
