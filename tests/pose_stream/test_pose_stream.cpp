// The pose stream's wire format and every rejection a receiver makes, with fixed vectors.
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

#include "heap_counter.hpp"
#include "moccd/pose_stream.hpp"

#include <CppUTest/TestHarness.h>

using moccd::PoseDatagram;
using moccd::StreamKey;
using moccd::StreamReject;
namespace ps = moccd::pose_stream;

namespace {

StreamKey test_key() {
  StreamKey key;
  for (int i = 0; i < 32; ++i) key.bytes[i] = static_cast<std::uint8_t>(i + 1);
  return key;
}

PoseDatagram test_pose() {
  PoseDatagram p;
  p.session = 0x0102030405060708ull;
  p.sequence = 42;
  p.frame_index = 17;
  p.capture_ns = 1000000123ull;
  p.publish_ns = 1004000456ull;
  p.state = 1;
  p.pose_valid = true;
  p.camera_mask = 0x07;
  p.cameras_used = 0x05;
  p.winner = 2;
  p.winner_model = 1;
  p.wta_rule = 3;
  p.converged = true;
  p.alert = 0;
  p.fit_failure = 0;
  p.iterations = 9;
  p.bad_frames = 1;
  // Every product in a statement of its own, rounded as make_golden.py rounds it: clang contracts
  // a * b + c within one expression into a fused multiply-add and at -O3 folds it exactly, which
  // changed these inputs (not their encoding) in the last bit.
  for (int i = 0; i < 3; ++i) {
    const double point_base = 0.1 * (i + 1);
    const double cov_base = 1e-4 * (i + 1);
    for (int j = 0; j < 3; ++j) {
      const double point_step = 0.01 * j;
      p.points[i][j] = point_base + point_step - 0.05;
    }
    for (int j = 0; j < 6; ++j) {
      const double cov_step = 1e-6 * j;
      p.point_cov[i][j] = cov_base + cov_step;
    }
  }
  for (int i = 0; i < 9; ++i) {
    p.phi[i] = 0.25 * i - 1.0;
    p.phi_var[i] = 1e-3 / (i + 1);
  }
  p.confirmation = 0.71;
  p.separation = 0.125;
  p.prediction_distance = 0.0042;
  return p;
}

// The datagram of test_pose() under test_key(), built independently from the layout in
// docs/pose-stream.md (Python's struct '<' packing, hmac and zlib.crc32), not by encode_pose().
const char* const kGoldenHex =
#include "golden_datagram.inc"
    ;

std::string to_hex(const std::uint8_t* data, std::size_t size) {
  static const char digits[] = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < size; ++i) {
    s += digits[data[i] >> 4];
    s += digits[data[i] & 15];
  }
  return s;
}

std::uint64_t bits_of(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Rewrites the checksum after a deliberate change, as a forger who knows the layout would.
void fix_checksum(std::uint8_t* d) {
  const std::uint32_t c = moccd::crc32(d, ps::kChecksumOffset);
  for (int i = 0; i < 4; ++i) d[ps::kChecksumOffset + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(c >> (8 * i));
}

}  // namespace

TEST_GROUP(PoseStreamFormat) {
  StreamKey key = test_key();
  std::uint8_t wire[ps::kDatagramSize] = {};
};

TEST(PoseStreamFormat, Crc32IsTheStandardCrc) {
  const char* check = "123456789";
  UNSIGNED_LONGS_EQUAL(0xCBF43926u, moccd::crc32(reinterpret_cast<const std::uint8_t*>(check), 9));
}

TEST(PoseStreamFormat, EncodingMatchesTheIndependentGoldenVector) {
  encode_pose(test_pose(), key, wire);
  STRCMP_EQUAL(kGoldenHex, to_hex(wire, sizeof wire).c_str());
  // The documented fixed fields, byte by byte.
  BYTES_EQUAL('M', wire[0]);
  BYTES_EQUAL('C', wire[1]);
  BYTES_EQUAL('P', wire[2]);
  BYTES_EQUAL('S', wire[3]);
  BYTES_EQUAL(1, wire[4]);
  BYTES_EQUAL(0, wire[5]);
  BYTES_EQUAL(ps::kDatagramSize & 0xFF, wire[6]);
  BYTES_EQUAL(ps::kDatagramSize >> 8, wire[7]);
  BYTES_EQUAL(42, wire[16]);  // sequence, little-endian
  BYTES_EQUAL(0x08, wire[8]);  // session's lowest byte first
}

TEST(PoseStreamFormat, RoundTripIsBitExact) {
  PoseDatagram in = test_pose();
  in.phi[3] = -0.0;
  in.phi[4] = std::numeric_limits<double>::denorm_min();
  in.separation = std::numeric_limits<double>::max();
  in.winner = -1;
  encode_pose(in, key, wire);
  PoseDatagram out;
  LONGS_EQUAL(static_cast<int>(StreamReject::kNone), static_cast<int>(decode_pose(wire, sizeof wire, key, out)));
  UNSIGNED_LONGLONGS_EQUAL(in.session, out.session);
  UNSIGNED_LONGLONGS_EQUAL(in.sequence, out.sequence);
  UNSIGNED_LONGLONGS_EQUAL(in.frame_index, out.frame_index);
  UNSIGNED_LONGLONGS_EQUAL(in.capture_ns, out.capture_ns);
  UNSIGNED_LONGLONGS_EQUAL(in.publish_ns, out.publish_ns);
  LONGS_EQUAL(in.state, out.state);
  CHECK(out.pose_valid);
  LONGS_EQUAL(in.camera_mask, out.camera_mask);
  LONGS_EQUAL(in.cameras_used, out.cameras_used);
  LONGS_EQUAL(-1, out.winner);
  LONGS_EQUAL(in.winner_model, out.winner_model);
  LONGS_EQUAL(in.wta_rule, out.wta_rule);
  CHECK(out.converged);
  LONGS_EQUAL(in.iterations, out.iterations);
  UNSIGNED_LONGS_EQUAL(in.bad_frames, out.bad_frames);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) UNSIGNED_LONGLONGS_EQUAL(bits_of(in.points[i][j]), bits_of(out.points[i][j]));
    for (int j = 0; j < 6; ++j) UNSIGNED_LONGLONGS_EQUAL(bits_of(in.point_cov[i][j]), bits_of(out.point_cov[i][j]));
  }
  for (int i = 0; i < 9; ++i) {
    UNSIGNED_LONGLONGS_EQUAL(bits_of(in.phi[i]), bits_of(out.phi[i]));
    UNSIGNED_LONGLONGS_EQUAL(bits_of(in.phi_var[i]), bits_of(out.phi_var[i]));
  }
  UNSIGNED_LONGLONGS_EQUAL(bits_of(in.confirmation), bits_of(out.confirmation));
  UNSIGNED_LONGLONGS_EQUAL(bits_of(in.separation), bits_of(out.separation));
  UNSIGNED_LONGLONGS_EQUAL(bits_of(in.prediction_distance), bits_of(out.prediction_distance));
  std::uint8_t again[ps::kDatagramSize];
  encode_pose(out, key, again);
  MEMCMP_EQUAL(wire, again, sizeof wire);
}

TEST(PoseStreamFormat, EncodeAndVerifyAllocateNothing) {
  moccd::StreamVerifier verifier(key);
  PoseDatagram p = test_pose();
  PoseDatagram out;
  int accepted = 0;
  moccd::test::HeapCounter heap;
  for (int i = 1; i <= 1000; ++i) {
    p.sequence = static_cast<std::uint64_t>(i);
    encode_pose(p, key, wire);
    accepted += verifier.verify(wire, sizeof wire, out) == StreamReject::kNone ? 1 : 0;
  }
  LONGS_EQUAL(0, heap.allocations());
  LONGS_EQUAL(1000, accepted);
}

TEST_GROUP(PoseStreamReject) {
  StreamKey key = test_key();
  std::uint8_t wire[ps::kDatagramSize + 64] = {};
  PoseDatagram out;

  void setup() override { encode_pose(test_pose(), key, wire); }
  StreamReject decode(std::size_t size) { return decode_pose(wire, size, key, out); }
};

#define REJECTS(expected, actual) \
  STRCMP_EQUAL(moccd::stream_reject_name(expected), moccd::stream_reject_name(actual))

TEST(PoseStreamReject, Truncated) {
  REJECTS(StreamReject::kTruncated, decode(ps::kDatagramSize - 1));
  REJECTS(StreamReject::kTruncated, decode(100));
  REJECTS(StreamReject::kTruncated, decode(0));
  REJECTS(StreamReject::kTruncated, decode(3));
}

TEST(PoseStreamReject, Oversized) {
  REJECTS(StreamReject::kOversized, decode(ps::kDatagramSize + 1));
  REJECTS(StreamReject::kOversized, decode(sizeof wire));
}

TEST(PoseStreamReject, BadMagic) {
  wire[0] = 'X';
  fix_checksum(wire);
  REJECTS(StreamReject::kBadMagic, decode(ps::kDatagramSize));
  REJECTS(StreamReject::kBadMagic, decode(10));
}

TEST(PoseStreamReject, UnknownVersion) {
  wire[4] = 2;
  fix_checksum(wire);
  REJECTS(StreamReject::kBadVersion, decode(ps::kDatagramSize));
  REJECTS(StreamReject::kBadVersion, decode(64));  // a shorter datagram of another version
}

TEST(PoseStreamReject, LengthFieldDisagrees) {
  wire[6] = static_cast<std::uint8_t>(wire[6] + 1);
  fix_checksum(wire);
  REJECTS(StreamReject::kBadLength, decode(ps::kDatagramSize));
}

TEST(PoseStreamReject, CorruptedBodyFailsTheChecksum) {
  wire[100] ^= 0x10;
  REJECTS(StreamReject::kBadChecksum, decode(ps::kDatagramSize));
  wire[100] ^= 0x10;
  wire[ps::kChecksumOffset] ^= 1;
  REJECTS(StreamReject::kBadChecksum, decode(ps::kDatagramSize));
}

TEST(PoseStreamReject, ForgedPoseWithValidChecksumFailsTheMac) {
  wire[64] ^= 0x01;  // move p1 a little
  fix_checksum(wire);
  REJECTS(StreamReject::kBadMac, decode(ps::kDatagramSize));
}

TEST(PoseStreamReject, CorruptedMac) {
  wire[ps::kDatagramSize - 1] ^= 0x80;
  REJECTS(StreamReject::kBadMac, decode(ps::kDatagramSize));
}

TEST(PoseStreamReject, WrongKey) {
  StreamKey other = key;
  other.bytes[31] ^= 1;
  REJECTS(StreamReject::kBadMac, decode_pose(wire, ps::kDatagramSize, other, out));
}

TEST(PoseStreamReject, AuthenticButOutOfRangeField) {
  PoseDatagram p = test_pose();
  p.state = 2;  // lost, yet pose_valid: contradictory
  encode_pose(p, key, wire);
  REJECTS(StreamReject::kBadField, decode(ps::kDatagramSize));
  p.state = 7;
  p.pose_valid = false;
  encode_pose(p, key, wire);
  REJECTS(StreamReject::kBadField, decode(ps::kDatagramSize));
}

TEST(PoseStreamReject, VerifierCountsEachReason) {
  moccd::StreamVerifier verifier(key);
  REJECTS(StreamReject::kNone, verifier.verify(wire, ps::kDatagramSize, out));
  REJECTS(StreamReject::kReplayed, verifier.verify(wire, ps::kDatagramSize, out));
  REJECTS(StreamReject::kTruncated, verifier.verify(wire, 10, out));
  wire[200] ^= 4;
  REJECTS(StreamReject::kBadChecksum, verifier.verify(wire, ps::kDatagramSize, out));
  UNSIGNED_LONGLONGS_EQUAL(1, verifier.count(StreamReject::kNone));
  UNSIGNED_LONGLONGS_EQUAL(1, verifier.count(StreamReject::kReplayed));
  UNSIGNED_LONGLONGS_EQUAL(1, verifier.count(StreamReject::kTruncated));
  UNSIGNED_LONGLONGS_EQUAL(1, verifier.count(StreamReject::kBadChecksum));
  UNSIGNED_LONGLONGS_EQUAL(3, verifier.rejected());
}

TEST_GROUP(PoseStreamReplay) {
  moccd::ReplayWindow window;
};

TEST(PoseStreamReplay, ReplayedSequenceIsRejected) {
  REJECTS(StreamReject::kNone, window.accept(5, 1));
  REJECTS(StreamReject::kNone, window.accept(5, 2));
  REJECTS(StreamReject::kReplayed, window.accept(5, 2));
  REJECTS(StreamReject::kReplayed, window.accept(5, 1));
}

TEST(PoseStreamReplay, LateButNewSequenceInsideTheWindowIsAcceptedOnce) {
  REJECTS(StreamReject::kNone, window.accept(5, 10));
  REJECTS(StreamReject::kNone, window.accept(5, 12));
  REJECTS(StreamReject::kNone, window.accept(5, 11));
  REJECTS(StreamReject::kReplayed, window.accept(5, 11));
  UNSIGNED_LONGLONGS_EQUAL(12, window.highest());
}

TEST(PoseStreamReplay, SequenceOlderThanTheWindowIsRejected) {
  REJECTS(StreamReject::kNone, window.accept(5, 100));
  REJECTS(StreamReject::kNone, window.accept(5, 100 - ps::kReplayWindow + 1));
  REJECTS(StreamReject::kTooOld, window.accept(5, 100 - ps::kReplayWindow));
  REJECTS(StreamReject::kTooOld, window.accept(5, 0));
  // A jump beyond the window forgets everything older.
  REJECTS(StreamReject::kNone, window.accept(5, 1000));
  REJECTS(StreamReject::kTooOld, window.accept(5, 101));
}

TEST(PoseStreamReplay, OldSessionIsRejectedAndNewSessionRestarts) {
  REJECTS(StreamReject::kNone, window.accept(7, 500));
  REJECTS(StreamReject::kOldSession, window.accept(6, 501));
  REJECTS(StreamReject::kNone, window.accept(8, 1));  // the daemon restarted
  REJECTS(StreamReject::kOldSession, window.accept(7, 501));
  REJECTS(StreamReject::kReplayed, window.accept(8, 1));
  UNSIGNED_LONGLONGS_EQUAL(8, window.session());
}

TEST_GROUP(StreamKeyFile) {
  char path[64] = {};
  moccd::Message error;
  StreamKey key;

  void setup() override {
    std::snprintf(path, sizeof path, "/tmp/moccd_key_test_%d", static_cast<int>(getpid()));
  }
  void teardown() override { std::remove(path); }
  void write(const char* text, mode_t mode) {
    std::remove(path);
    FILE* f = std::fopen(path, "w");
    CHECK(f != nullptr);
    std::fputs(text, f);
    std::fclose(f);
    CHECK(chmod(path, mode) == 0);
  }
};

static const char kHexKey[] = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1eFF\n";

TEST(StreamKeyFile, PrivateFileIsRead) {
  write(kHexKey, 0600);
  CHECK(moccd::ok(moccd::load_stream_key(path, key, error)));
  BYTES_EQUAL(0x00, key.bytes[0]);
  BYTES_EQUAL(0x1e, key.bytes[30]);
  BYTES_EQUAL(0xff, key.bytes[31]);
  write(kHexKey, 0640);
  CHECK(moccd::ok(moccd::load_stream_key(path, key, error)));
}

TEST(StreamKeyFile, WorldReadableKeyIsRefused) {
  write(kHexKey, 0644);
  LONGS_EQUAL(static_cast<int>(moccd::Status::kInvalidArgument),
              static_cast<int>(moccd::load_stream_key(path, key, error)));
  CHECK(std::strstr(error.c_str(), "0644") != nullptr);
  write(kHexKey, 0660);  // group may change it
  CHECK(!moccd::ok(moccd::load_stream_key(path, key, error)));
}

TEST(StreamKeyFile, MissingFile) {
  LONGS_EQUAL(static_cast<int>(moccd::Status::kMissing),
              static_cast<int>(moccd::load_stream_key("/nonexistent/moccd.key", key, error)));
}

TEST(StreamKeyFile, OversizedFileIsRefused) {
  std::string big(ps::kMaxKeyFileBytes + 1, ' ');
  big.replace(0, 64, std::string(kHexKey, 64));
  write(big.c_str(), 0600);
  CHECK(!moccd::ok(moccd::load_stream_key(path, key, error)));
  CHECK(std::strstr(error.c_str(), "larger than") != nullptr);
}

TEST(StreamKeyFile, MalformedKeysAreRefused) {
  CHECK(!moccd::ok(moccd::parse_stream_key("abcd", 4, key, error)));
  std::string bad(kHexKey, 64);
  bad[10] = 'g';
  CHECK(!moccd::ok(moccd::parse_stream_key(bad.c_str(), bad.size(), key, error)));
  const std::string zeros(64, '0');
  CHECK(!moccd::ok(moccd::parse_stream_key(zeros.c_str(), zeros.size(), key, error)));
  CHECK(moccd::ok(moccd::parse_stream_key(kHexKey, sizeof kHexKey - 1, key, error)));
}
