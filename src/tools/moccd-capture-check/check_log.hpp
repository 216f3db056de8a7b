// Failure bookkeeping of the checks: the first reason is kept for the result line.
#pragma once

#include <cstdarg>
#include <cstdio>

namespace moccd {
namespace tools {

class CheckLog {
 public:
  __attribute__((format(printf, 3, 4))) bool expect(bool condition, const char* format, ...) {
    if (condition) return true;
    char text[256];
    va_list args;
    va_start(args, format);
    std::vsnprintf(text, sizeof text, format, args);
    va_end(args);
    std::printf("check failed: %s\n", text);
    if (failures_++ == 0) std::snprintf(first_, sizeof first_, "%s", text);
    return false;
  }
  int failures() const { return failures_; }
  const char* first() const { return first_; }

 private:
  int failures_ = 0;
  char first_[256] = {};
};

}  // namespace tools
}  // namespace moccd
