// Encoding and verification of the pose datagram (layout: docs/pose-stream.md). Every field is
// written byte by byte in little-endian order, so the wire format does not depend on the host's
// byte order, padding or struct layout.
#include "moccd/pose_stream.hpp"

#include <sodium.h>

#include <cstring>

namespace moccd {
namespace {

using namespace pose_stream;

// Offsets of the version-1 layout.
constexpr std::size_t kOffMagic = 0;
constexpr std::size_t kOffVersion = 4;
constexpr std::size_t kOffLength = 6;
constexpr std::size_t kOffSession = 8;
constexpr std::size_t kOffSequence = 16;
constexpr std::size_t kOffFrame = 24;
constexpr std::size_t kOffCapture = 32;
constexpr std::size_t kOffPublish = 40;
constexpr std::size_t kOffState = 48;
constexpr std::size_t kOffPoseValid = 49;
constexpr std::size_t kOffCameraMask = 50;
constexpr std::size_t kOffCamerasUsed = 51;
constexpr std::size_t kOffWinner = 52;
constexpr std::size_t kOffWinnerModel = 53;
constexpr std::size_t kOffRule = 54;
constexpr std::size_t kOffConverged = 55;
constexpr std::size_t kOffAlert = 56;
constexpr std::size_t kOffFailure = 57;
constexpr std::size_t kOffIterations = 58;
constexpr std::size_t kOffBadFrames = 60;
constexpr std::size_t kOffPoints = 64;        // 9 doubles
constexpr std::size_t kOffPhi = 136;          // 9 doubles
constexpr std::size_t kOffPointCov = 208;     // 18 doubles
constexpr std::size_t kOffPhiVar = 352;       // 9 doubles
constexpr std::size_t kOffConfirmation = 424;
constexpr std::size_t kOffSeparation = 432;
constexpr std::size_t kOffPredictionDistance = 440;
static_assert(kOffPredictionDistance + 8 == kChecksumOffset, "layout: checksum follows the body");
static_assert(kChecksumOffset + 4 == kMacOffset, "layout: MAC follows the checksum");
static_assert(kMacOffset + kMacSize == kDatagramSize, "layout: MAC ends the datagram");
static_assert(crypto_auth_hmacsha256_BYTES == kMacSize, "HMAC-SHA256 tag size");
static_assert(kDatagramSize <= 0xFFFF, "the length field is 16 bits");

void put_u8(std::uint8_t* out, std::size_t at, std::uint8_t v) { out[at] = v; }
void put_u16(std::uint8_t* out, std::size_t at, std::uint16_t v) {
  out[at] = static_cast<std::uint8_t>(v);
  out[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* out, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put_u64(std::uint8_t* out, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
// IEEE-754 binary64, its bit pattern as a little-endian 64-bit integer.
void put_f64(std::uint8_t* out, std::size_t at, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  put_u64(out, at, bits);
}

std::uint16_t get_u16(const std::uint8_t* in, std::size_t at) {
  return static_cast<std::uint16_t>(in[at] | (in[at + 1] << 8));
}
std::uint32_t get_u32(const std::uint8_t* in, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(in[at + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}
std::uint64_t get_u64(const std::uint8_t* in, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(in[at + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}
double get_f64(const std::uint8_t* in, std::size_t at) {
  const std::uint64_t bits = get_u64(in, at);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void mac_of(const std::uint8_t* data, const StreamKey& key, std::uint8_t tag[kMacSize]) {
  crypto_auth_hmacsha256_state state;
  crypto_auth_hmacsha256_init(&state, key.bytes, kKeySize);
  crypto_auth_hmacsha256_update(&state, data, kMacOffset);
  crypto_auth_hmacsha256_final(&state, tag);
  sodium_memzero(&state, sizeof state);
}

}  // namespace

const char* stream_reject_name(StreamReject reason) {
  switch (reason) {
    case StreamReject::kNone: return "accepted";
    case StreamReject::kTruncated: return "truncated";
    case StreamReject::kOversized: return "oversized";
    case StreamReject::kBadMagic: return "bad_magic";
    case StreamReject::kBadVersion: return "bad_version";
    case StreamReject::kBadLength: return "bad_length";
    case StreamReject::kBadChecksum: return "bad_checksum";
    case StreamReject::kBadMac: return "bad_mac";
    case StreamReject::kBadField: return "bad_field";
    case StreamReject::kReplayed: return "replayed";
    case StreamReject::kTooOld: return "too_old";
    case StreamReject::kOldSession: return "old_session";
    case StreamReject::kCount: break;
  }
  return "unknown";
}

void encode_pose(const PoseDatagram& p, const StreamKey& key, std::uint8_t out[kDatagramSize]) {
  put_u32(out, kOffMagic, kMagic);
  put_u16(out, kOffVersion, kVersion);
  put_u16(out, kOffLength, static_cast<std::uint16_t>(kDatagramSize));
  put_u64(out, kOffSession, p.session);
  put_u64(out, kOffSequence, p.sequence);
  put_u64(out, kOffFrame, p.frame_index);
  put_u64(out, kOffCapture, p.capture_ns);
  put_u64(out, kOffPublish, p.publish_ns);
  put_u8(out, kOffState, p.state);
  put_u8(out, kOffPoseValid, p.pose_valid ? 1 : 0);
  put_u8(out, kOffCameraMask, p.camera_mask);
  put_u8(out, kOffCamerasUsed, p.cameras_used);
  put_u8(out, kOffWinner, static_cast<std::uint8_t>(p.winner));
  put_u8(out, kOffWinnerModel, p.winner_model);
  put_u8(out, kOffRule, p.wta_rule);
  put_u8(out, kOffConverged, p.converged ? 1 : 0);
  put_u8(out, kOffAlert, p.alert);
  put_u8(out, kOffFailure, p.fit_failure);
  put_u16(out, kOffIterations, p.iterations);
  put_u32(out, kOffBadFrames, p.bad_frames);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) put_f64(out, kOffPoints + 8 * (3 * i + j), p.points[i][j]);
    for (std::size_t j = 0; j < 6; ++j) put_f64(out, kOffPointCov + 8 * (6 * i + j), p.point_cov[i][j]);
  }
  for (std::size_t i = 0; i < 9; ++i) {
    put_f64(out, kOffPhi + 8 * i, p.phi[i]);
    put_f64(out, kOffPhiVar + 8 * i, p.phi_var[i]);
  }
  put_f64(out, kOffConfirmation, p.confirmation);
  put_f64(out, kOffSeparation, p.separation);
  put_f64(out, kOffPredictionDistance, p.prediction_distance);
  put_u32(out, kChecksumOffset, crc32(out, kChecksumOffset));
  mac_of(out, key, out + kMacOffset);
}

StreamReject decode_pose(const std::uint8_t* in, std::size_t size, const StreamKey& key,
                         PoseDatagram& p) {
  // Cheap checks first, so that noise costs no HMAC; only the MAC decides authenticity.
  if (size < kDatagramSize) {
    // A short datagram of another version would still name its version: report that instead.
    if (size >= kOffLength && get_u32(in, kOffMagic) == kMagic && get_u16(in, kOffVersion) != kVersion)
      return StreamReject::kBadVersion;
    if (size >= 4 && get_u32(in, kOffMagic) != kMagic) return StreamReject::kBadMagic;
    return StreamReject::kTruncated;
  }
  if (get_u32(in, kOffMagic) != kMagic) return StreamReject::kBadMagic;
  if (get_u16(in, kOffVersion) != kVersion) return StreamReject::kBadVersion;
  if (size > kDatagramSize) return StreamReject::kOversized;
  if (get_u16(in, kOffLength) != kDatagramSize) return StreamReject::kBadLength;
  if (get_u32(in, kChecksumOffset) != crc32(in, kChecksumOffset)) return StreamReject::kBadChecksum;
  std::uint8_t tag[kMacSize];
  mac_of(in, key, tag);
  const bool authentic = sodium_memcmp(tag, in + kMacOffset, kMacSize) == 0;  // constant time
  sodium_memzero(tag, sizeof tag);
  if (!authentic) return StreamReject::kBadMac;

  const std::uint8_t state = in[kOffState];
  const std::uint8_t valid = in[kOffPoseValid];
  const std::uint8_t converged = in[kOffConverged];
  if (state > 2 || valid > 1 || converged > 1 || (valid == 1 && state == 2) ||
      in[kOffAlert] > static_cast<std::uint8_t>(StreamAlert::kShutdown))
    return StreamReject::kBadField;

  p.session = get_u64(in, kOffSession);
  p.sequence = get_u64(in, kOffSequence);
  p.frame_index = get_u64(in, kOffFrame);
  p.capture_ns = get_u64(in, kOffCapture);
  p.publish_ns = get_u64(in, kOffPublish);
  p.state = state;
  p.pose_valid = valid == 1;
  p.camera_mask = in[kOffCameraMask];
  p.cameras_used = in[kOffCamerasUsed];
  p.winner = static_cast<std::int8_t>(in[kOffWinner]);
  p.winner_model = in[kOffWinnerModel];
  p.wta_rule = in[kOffRule];
  p.converged = converged == 1;
  p.alert = in[kOffAlert];
  p.fit_failure = in[kOffFailure];
  p.iterations = get_u16(in, kOffIterations);
  p.bad_frames = get_u32(in, kOffBadFrames);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) p.points[i][j] = get_f64(in, kOffPoints + 8 * (3 * i + j));
    for (std::size_t j = 0; j < 6; ++j) p.point_cov[i][j] = get_f64(in, kOffPointCov + 8 * (6 * i + j));
  }
  for (std::size_t i = 0; i < 9; ++i) {
    p.phi[i] = get_f64(in, kOffPhi + 8 * i);
    p.phi_var[i] = get_f64(in, kOffPhiVar + 8 * i);
  }
  p.confirmation = get_f64(in, kOffConfirmation);
  p.separation = get_f64(in, kOffSeparation);
  p.prediction_distance = get_f64(in, kOffPredictionDistance);
  return StreamReject::kNone;
}

StreamReject ReplayWindow::accept(std::uint64_t session, std::uint64_t sequence) {
  if (!started_ || session > session_) {
    started_ = true;
    session_ = session;
    highest_ = sequence;
    seen_ = 1;
    return StreamReject::kNone;
  }
  if (session < session_) return StreamReject::kOldSession;
  if (sequence > highest_) {
    const std::uint64_t shift = sequence - highest_;
    seen_ = shift >= static_cast<std::uint64_t>(kReplayWindow) ? 0 : seen_ << shift;
    seen_ |= 1;
    highest_ = sequence;
    return StreamReject::kNone;
  }
  const std::uint64_t age = highest_ - sequence;
  if (age >= static_cast<std::uint64_t>(kReplayWindow)) return StreamReject::kTooOld;
  const std::uint64_t bit = std::uint64_t{1} << age;
  if (seen_ & bit) return StreamReject::kReplayed;
  seen_ |= bit;
  return StreamReject::kNone;
}

StreamReject StreamVerifier::verify(const std::uint8_t* data, std::size_t size, PoseDatagram& out) {
  StreamReject reason = decode_pose(data, size, key_, out);
  if (reason == StreamReject::kNone) reason = window_.accept(out.session, out.sequence);
  ++counts_[static_cast<int>(reason)];
  return reason;
}

std::uint64_t StreamVerifier::rejected() const {
  std::uint64_t n = 0;
  for (int i = 1; i < static_cast<int>(StreamReject::kCount); ++i) n += counts_[i];
  return n;
}

}  // namespace moccd
