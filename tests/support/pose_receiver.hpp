// The controller's end of the pose stream in a test: a UDP socket on 127.0.0.1 (a free port the
// kernel picks) and the stream's verifier. drain() hands on every datagram that has arrived and
// verifies; it allocates nothing, so it may run inside a no-heap section.
#pragma once

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>

#include "moccd/pose_stream.hpp"

namespace moccd {
namespace test {

class PoseReceiver {
 public:
  explicit PoseReceiver(const StreamKey& key) : verifier_(key) {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return;
    socklen_t len = sizeof addr;
    if (getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) == 0) port_ = ntohs(addr.sin_port);
    // A burst of results while the test is busy elsewhere must not overflow the socket.
    const int big = 1 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  }
  ~PoseReceiver() {
    if (fd_ >= 0) close(fd_);
  }
  PoseReceiver(const PoseReceiver&) = delete;
  PoseReceiver& operator=(const PoseReceiver&) = delete;

  // 0 when the socket could not be bound.
  int port() const { return port_; }
  const StreamVerifier& verifier() const { return verifier_; }

  // Calls on_pose(const PoseDatagram&) for each verified datagram waiting; returns when none is.
  template <typename OnPose>
  void drain(OnPose&& on_pose) {
    std::uint8_t buf[1024];
    PoseDatagram pose;
    for (;;) {
      const ssize_t n = recv(fd_, buf, sizeof buf, MSG_DONTWAIT | MSG_TRUNC);
      if (n < 0) return;
      if (verifier_.verify(buf, static_cast<std::size_t>(n), pose) != StreamReject::kNone) continue;
      on_pose(pose);
    }
  }

 private:
  int fd_ = -1;
  int port_ = 0;
  StreamVerifier verifier_;
};

}  // namespace test
}  // namespace moccd
