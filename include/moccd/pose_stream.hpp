// The pose stream from the sensor head to the robot cell: one fixed-size UDP datagram per tracked
// frame, little-endian, with a CRC32 and an HMAC-SHA256 under a shared key. The layout is in
// docs/pose-stream.md. Encoding and verifying are heap-free (steady state on both ends).
#pragma once

#include <cstddef>
#include <cstdint>

#include "moccd/status.hpp"

namespace moccd {
namespace pose_stream {

inline constexpr std::uint32_t kMagic = 0x5350434Du;  // bytes "MCPS" on the wire
inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kDatagramSize = 484;      // every datagram of version 1, MAC included
inline constexpr std::size_t kChecksumOffset = 448;    // CRC32 over bytes [0, 448)
inline constexpr std::size_t kMacOffset = 452;         // HMAC-SHA256 over bytes [0, 452)
inline constexpr std::size_t kMacSize = 32;
inline constexpr std::size_t kKeySize = 32;
inline constexpr int kReplayWindow = 64;                // sequence numbers a receiver may see late
inline constexpr std::size_t kMaxKeyFileBytes = 128;    // 64 hex digits and some white space

}  // namespace pose_stream

// Why a datagram carries a pose the tracker could not give (field `alert`).
enum class StreamAlert : std::uint8_t {
  kNone = 0,
  kTrackingStalled = 1,  // no tracking result within the configured bound
  kCameraLost = 2,       // a camera stopped delivering (device gone or error)
  kShutdown = 3,         // the daemon is stopping: the last datagram of a session
};

// One datagram's content. Enumerations travel as their integer values (TrackState, MotionModel,
// WtaRule, FitFailure of moccd/track_output.hpp).
struct PoseDatagram {
  std::uint64_t session = 0;   // increases with every start of the daemon
  std::uint64_t sequence = 0;  // 1, 2, 3 ... within a session, no gaps
  std::uint64_t frame_index = 0;
  std::uint64_t capture_ns = 0;  // CLOCK_MONOTONIC of the head: capture of the frame set
  std::uint64_t publish_ns = 0;  // CLOCK_MONOTONIC of the head: when the datagram was sent
  std::uint8_t state = 2;        // 0 tracking, 1 degraded, 2 lost
  bool pose_valid = false;       // the only thing a consumer needs to trust the pose
  std::uint8_t camera_mask = 0;  // cameras that delivered an image (bit c: camera c)
  std::uint8_t cameras_used = 0;
  std::int8_t winner = -1;       // filter of the bank that won, -1 none
  std::uint8_t winner_model = 0;
  std::uint8_t wta_rule = 0;
  bool converged = false;
  std::uint8_t alert = 0;        // StreamAlert
  std::uint8_t fit_failure = 0;
  std::uint16_t iterations = 0;
  std::uint32_t bad_frames = 0;
  double points[3][3] = {};      // p1 (elbow), p2 (wrist), p3 (fingertip), world frame, metres
  double phi[9] = {};
  double point_cov[3][6] = {};   // per point: xx, xy, xz, yy, yz, zz (m^2)
  double phi_var[9] = {};        // diagonal of phi's covariance
  double confirmation = 0;
  double separation = 0;
  double prediction_distance = 0;
};

enum class StreamReject : std::uint8_t {
  kNone = 0,
  kTruncated,    // shorter than a version-1 datagram
  kOversized,    // longer than a version-1 datagram
  kBadMagic,
  kBadVersion,
  kBadLength,    // the length field disagrees with the size
  kBadChecksum,  // CRC32 mismatch: corrupted in transit
  kBadMac,       // HMAC mismatch: not from a holder of the key
  kBadField,     // authenticated, but a field is out of its range
  kReplayed,     // a sequence number seen before
  kTooOld,       // a sequence number older than the replay window
  kOldSession,   // a session older than the current one
  kCount,
};
const char* stream_reject_name(StreamReject reason);

struct StreamKey {
  std::uint8_t bytes[pose_stream::kKeySize] = {};
};

// Reads a key file: 64 hexadecimal digits (white space around them allowed), at most
// kMaxKeyFileBytes. Refuses anything but a regular file, a file others may read or write, a file
// its group may write, and an all-zero key. Init only.
Status load_stream_key(const char* path, StreamKey& key, Message& error);

// Parses the 64 hexadecimal digits of a key (white space around them allowed).
Status parse_stream_key(const char* text, std::size_t length, StreamKey& key, Message& error);

// Writes the datagram (exactly kDatagramSize bytes) with its checksum and MAC.
void encode_pose(const PoseDatagram& pose, const StreamKey& key,
                 std::uint8_t out[pose_stream::kDatagramSize]);

// Checks layout, checksum and MAC (in constant time) and decodes. No replay check: see
// ReplayWindow. Returns kNone when `out` holds an authentic datagram.
StreamReject decode_pose(const std::uint8_t* data, std::size_t size, const StreamKey& key,
                         PoseDatagram& out);

std::uint32_t crc32(const std::uint8_t* data, std::size_t size);

// Replay protection of a receiver: (session, sequence) must be new. A newer session (the daemon
// restarted) resets the window; within a session, up to kReplayWindow late datagrams are accepted
// once each. Call only with authenticated datagrams.
class ReplayWindow {
 public:
  StreamReject accept(std::uint64_t session, std::uint64_t sequence);
  std::uint64_t session() const { return session_; }
  std::uint64_t highest() const { return highest_; }

 private:
  bool started_ = false;
  std::uint64_t session_ = 0;
  std::uint64_t highest_ = 0;
  std::uint64_t seen_ = 0;  // bit i: sequence highest_ - i was accepted
};

// A receiver's whole check: decode, authenticate, replay window, and a count per reason.
class StreamVerifier {
 public:
  explicit StreamVerifier(const StreamKey& key) : key_(key) {}
  StreamReject verify(const std::uint8_t* data, std::size_t size, PoseDatagram& out);
  std::uint64_t count(StreamReject reason) const {
    return counts_[static_cast<int>(reason)];
  }
  std::uint64_t rejected() const;

 private:
  StreamKey key_;
  ReplayWindow window_;
  std::uint64_t counts_[static_cast<int>(StreamReject::kCount)] = {};
};

}  // namespace moccd
