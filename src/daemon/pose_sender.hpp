// The sending end of the pose stream: one UDP socket connected to the configured destination,
// opened at init. The daemon never reads from it and binds no port of its own choosing, so it
// offers nothing to connect to. send() does not allocate.
#pragma once

#include <netinet/in.h>

#include <cstdint>

#include "moccd/pose_stream.hpp"
#include "moccd/status.hpp"

namespace moccd {
namespace daemon {

// "a.b.c.d:port" into an IPv4 socket address.
Status parse_destination(const char* text, sockaddr_in& out, Message& error);

class PoseSender {
 public:
  PoseSender() = default;
  ~PoseSender();
  PoseSender(const PoseSender&) = delete;
  PoseSender& operator=(const PoseSender&) = delete;

  Status open(const sockaddr_in& destination, const StreamKey& key, Message& error);
  void close();

  // Encodes and sends one datagram. False when the kernel refused it (counted).
  bool send(const PoseDatagram& pose);

  std::uint64_t sent() const { return sent_; }
  std::uint64_t failed() const { return failed_; }

 private:
  int fd_ = -1;
  StreamKey key_;
  std::uint8_t buffer_[pose_stream::kDatagramSize] = {};
  std::uint64_t sent_ = 0;
  std::uint64_t failed_ = 0;
};

}  // namespace daemon
}  // namespace moccd
