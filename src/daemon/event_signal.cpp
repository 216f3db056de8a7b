#include "daemon/event_signal.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>

namespace moccd {
namespace daemon {

EventSignal::EventSignal() : fd_(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {}

EventSignal::~EventSignal() {
  if (fd_ >= 0) close(fd_);
}

void EventSignal::notify() {
  const std::uint64_t one = 1;
  // Only fails when the counter would overflow, which means a notification is pending anyway.
  [[maybe_unused]] const ssize_t n = write(fd_, &one, sizeof one);
}

bool EventSignal::wait(int timeout_ms) {
  pollfd pfd{fd_, POLLIN, 0};
  int ready;
  do {
    ready = poll(&pfd, 1, timeout_ms);
  } while (ready < 0 && errno == EINTR);
  if (ready <= 0) return false;
  std::uint64_t count = 0;
  [[maybe_unused]] const ssize_t n = read(fd_, &count, sizeof count);
  return true;
}

}  // namespace daemon
}  // namespace moccd
