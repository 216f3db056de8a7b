#include "daemon/pose_sender.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace moccd {
namespace daemon {

Status parse_destination(const char* text, sockaddr_in& out, Message& error) {
  const char* colon = std::strrchr(text, ':');
  char host[64];
  const std::size_t host_length = colon == nullptr ? 0 : static_cast<std::size_t>(colon - text);
  if (colon == nullptr || host_length == 0 || host_length >= sizeof host) {
    error.set("'%s' is not ADDRESS:PORT", text);
    return Status::kInvalidArgument;
  }
  std::memcpy(host, text, host_length);
  host[host_length] = '\0';
  char* end = nullptr;
  errno = 0;
  const long port = std::strtol(colon + 1, &end, 10);
  if (errno != 0 || end == colon + 1 || *end != '\0' || port < 1 || port > 65535) {
    error.set("'%s': the port must be 1..65535", text);
    return Status::kInvalidArgument;
  }
  std::memset(&out, 0, sizeof out);
  out.sin_family = AF_INET;
  out.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host, &out.sin_addr) != 1) {
    error.set("'%s': '%s' is not an IPv4 address", text, host);
    return Status::kInvalidArgument;
  }
  const std::uint32_t a = ntohl(out.sin_addr.s_addr);
  // The stream goes to one controller: no broadcast, multicast or unspecified address.
  if (a == 0 || a == 0xFFFFFFFFu || (a >> 28) == 0xE) {
    error.set("'%s': the destination must be a unicast address", text);
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

PoseSender::~PoseSender() { close(); }

Status PoseSender::open(const sockaddr_in& destination, const StreamKey& key, Message& error) {
  close();
  key_ = key;
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error.set("socket: %s", std::strerror(errno));
    return Status::kIoError;
  }
  if (connect(fd_, reinterpret_cast<const sockaddr*>(&destination), sizeof destination) != 0) {
    error.set("connect to the pose destination: %s", std::strerror(errno));
    close();
    return Status::kIoError;
  }
  // Nothing is ever read from this socket: refuse reception so nothing queues up there.
  shutdown(fd_, SHUT_RD);
  return Status::kOk;
}

void PoseSender::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool PoseSender::send(const PoseDatagram& pose) {
  encode_pose(pose, key_, buffer_);
  // A controller that is not listening yet makes the kernel report ECONNREFUSED: counted, and the
  // next datagram is tried as usual.
  const ssize_t n = ::send(fd_, buffer_, sizeof buffer_, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof buffer_)) {
    ++sent_;
    return true;
  }
  ++failed_;
  return false;
}

}  // namespace daemon
}  // namespace moccd
