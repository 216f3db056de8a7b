#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>

#include "v4l2/v4l2_system.hpp"

namespace moccd {
namespace hal {
namespace {

class PosixV4l2System final : public V4l2System {
 public:
  int open(const char* path, int flags) override { return ::open(path, flags); }
  int close(int fd) override { return ::close(fd); }
  int ioctl(int fd, unsigned long request, void* argument) override {
    // A signal may interrupt a blocking ioctl; the request itself is then still to be made.
    int result;
    do {
      result = ::ioctl(fd, request, argument);
    } while (result == -1 && errno == EINTR);
    return result;
  }
  int poll(struct pollfd* fds, nfds_t count, int timeout_ms) override {
    return ::poll(fds, count, timeout_ms);
  }
  void* mmap(std::size_t length, int fd, std::int64_t offset) override {
    return ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_SHARED, fd,
                  static_cast<off_t>(offset));
  }
  int munmap(void* address, std::size_t length) override { return ::munmap(address, length); }
  std::uint64_t monotonic_ns() override {
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    return static_cast<std::uint64_t>(now.tv_sec) * 1000000000ull +
           static_cast<std::uint64_t>(now.tv_nsec);
  }
};

}  // namespace

V4l2System& posix_v4l2_system() {
  static PosixV4l2System system;
  return system;
}

}  // namespace hal
}  // namespace moccd
