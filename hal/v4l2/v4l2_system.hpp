// The seam under the V4L2 backend: every system call it makes goes through this interface, so host
// tests can stand in a fake device (tests/v4l2/fake_v4l2.hpp) and the board uses the real calls.
// Each call behaves like its POSIX namesake: -1 (or MAP_FAILED) and errno on failure.
#pragma once

#include <poll.h>

#include <cstddef>
#include <cstdint>

namespace moccd {
namespace hal {

class V4l2System {
 public:
  virtual ~V4l2System() = default;
  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* argument) = 0;
  virtual int poll(struct pollfd* fds, nfds_t count, int timeout_ms) = 0;
  // mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, offset)
  virtual void* mmap(std::size_t length, int fd, std::int64_t offset) = 0;
  virtual int munmap(void* address, std::size_t length) = 0;
  // CLOCK_MONOTONIC, the clock V4L2 buffer timestamps are taken from.
  virtual std::uint64_t monotonic_ns() = 0;
};

// The real system calls. A static object: nothing is allocated.
V4l2System& posix_v4l2_system();

}  // namespace hal
}  // namespace moccd
