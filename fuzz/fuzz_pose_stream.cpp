// The receiver's whole check (StreamVerifier: layout, CRC32, HMAC, replay window) on a series of
// arbitrary datagrams, and the key parser on the input as text. The input is split into datagrams
// by a 2-byte little-endian length before each; a length with its top bit set marks a datagram the
// harness seals (length, CRC and MAC made right with the shared key) so the fuzzer also reaches
// the field checks and the replay window behind the MAC.
// Invariants: an accepted datagram never claims a valid pose with state lost, and the same bytes
// are never accepted twice.
#include <sodium.h>

#include <cstdint>
#include <cstring>

#include "fuzz_checks.hpp"
#include "moccd/pose_stream.hpp"

namespace {

using namespace moccd;

StreamKey fuzz_key() {
  StreamKey key;
  for (std::size_t i = 0; i < pose_stream::kKeySize; ++i) key.bytes[i] = static_cast<std::uint8_t>(7 * i + 1);
  return key;
}

// What a holder of the key would have sent with these bytes (size is kDatagramSize).
void seal(std::uint8_t* d, const StreamKey& key) {
  d[6] = static_cast<std::uint8_t>(pose_stream::kDatagramSize & 0xFF);  // length field
  d[7] = static_cast<std::uint8_t>(pose_stream::kDatagramSize >> 8);
  const std::uint32_t crc = crc32(d, pose_stream::kChecksumOffset);
  for (int i = 0; i < 4; ++i) d[pose_stream::kChecksumOffset + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  crypto_auth_hmacsha256_state state;
  crypto_auth_hmacsha256_init(&state, key.bytes, pose_stream::kKeySize);
  crypto_auth_hmacsha256_update(&state, d, pose_stream::kMacOffset);
  crypto_auth_hmacsha256_final(&state, d + pose_stream::kMacOffset);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const StreamKey key = fuzz_key();
  StreamKey parsed;
  Message error;
  if (!ok(parse_stream_key(reinterpret_cast<const char*>(data), size, parsed, error)) && error.empty())
    fuzz::broken("a refused key gave no message");

  StreamVerifier verifier(key);
  static std::uint8_t accepted[64][pose_stream::kDatagramSize];
  int accepted_count = 0;
  std::size_t at = 0;
  while (at + 2 <= size) {
    const unsigned header = data[at] | (data[at + 1] << 8);
    at += 2;
    const bool sealed = (header & 0x8000u) != 0;
    std::size_t length = header & 0x7FFFu;
    if (length > size - at) length = size - at;
    // A copy the size of what arrived, so reads past it are caught.
    std::uint8_t* datagram = new std::uint8_t[length > 0 ? length : 1];
    if (length > 0) std::memcpy(datagram, data + at, length);
    at += length;
    if (sealed && length == pose_stream::kDatagramSize) seal(datagram, key);
    PoseDatagram pose;
    const StreamReject reason = verifier.verify(datagram, length, pose);
    if (reason == StreamReject::kNone) {
      if (pose.pose_valid && pose.state == 2) fuzz::broken("valid pose with state lost");
      if (length != pose_stream::kDatagramSize) fuzz::broken("accepted a datagram of the wrong size");
      for (int i = 0; i < accepted_count; ++i) {
        if (std::memcmp(accepted[i], datagram, length) == 0) fuzz::broken("the same datagram accepted twice");
      }
      if (accepted_count < 64) std::memcpy(accepted[accepted_count++], datagram, length);
    }
    delete[] datagram;
  }
  return 0;
}
