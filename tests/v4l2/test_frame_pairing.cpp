// The pairing rule on its own: which frames form a set, when to wait, what is unpaired.
#include "v4l2/frame_pairing.hpp"

#include <CppUTest/TestHarness.h>

using moccd::hal::decide_pairing;
using moccd::hal::PairingDecision;
using moccd::hal::PairingHead;
using moccd::hal::PairingMode;
using moccd::hal::PairingRules;
using moccd::hal::pairing_rules_with_defaults;

namespace {

constexpr std::uint64_t kMs = 1000000ull;

PairingHead head(std::uint64_t stamp_ms, std::uint32_t sequence, std::uint64_t arrival_ms = 100) {
  PairingHead h;
  h.expected = true;
  h.has_frame = true;
  h.timestamp_ns = stamp_ms * kMs;
  h.sequence = sequence;
  h.arrival_ns = arrival_ms * kMs;
  return h;
}

PairingHead empty_head() {
  PairingHead h;
  h.expected = true;
  return h;
}

}  // namespace

TEST_GROUP(FramePairing) {
  PairingRules rules;
  void setup() override {
    rules.tolerance_ns = 16 * kMs;
    rules.partner_timeout_ns = 66 * kMs;
    rules.min_cameras = 2;
  }
};

TEST(FramePairing, ThreeFramesWithinToleranceFormOneSet) {
  const PairingHead heads[] = {head(50, 7), head(40, 3), head(55, 9)};
  const PairingDecision d = decide_pairing(heads, 3, rules, 100 * kMs);
  LONGS_EQUAL(PairingDecision::kDeliver, d.kind);
  LONGS_EQUAL(0x7, d.camera_mask);
  LONGS_EQUAL(1, d.anchor);
}

TEST(FramePairing, ACameraThatMissedTheInstantIsLeftOut) {
  // Camera 2's oldest frame is 30 ms later: it lost the frame at 40 ms.
  const PairingHead heads[] = {head(45, 1), head(40, 1), head(70, 1)};
  const PairingDecision d = decide_pairing(heads, 3, rules, 100 * kMs);
  LONGS_EQUAL(PairingDecision::kDeliver, d.kind);
  LONGS_EQUAL(0x3, d.camera_mask);
}

TEST(FramePairing, WaitsForAnExpectedCameraUntilThePartnerTimeout) {
  const PairingHead heads[] = {head(40, 1, 100), head(42, 1, 100), empty_head()};
  PairingDecision d = decide_pairing(heads, 3, rules, 120 * kMs);
  LONGS_EQUAL(PairingDecision::kWait, d.kind);
  CHECK_EQUAL(166 * kMs, d.wait_until_ns);
  d = decide_pairing(heads, 3, rules, 166 * kMs);
  LONGS_EQUAL(PairingDecision::kDeliver, d.kind);
  LONGS_EQUAL(0x3, d.camera_mask);
}

TEST(FramePairing, ACameraNotExpectedIsNotWaitedFor) {
  PairingHead heads[] = {head(40, 1), head(42, 1), empty_head()};
  heads[2].expected = false;
  const PairingDecision d = decide_pairing(heads, 3, rules, 100 * kMs);
  LONGS_EQUAL(PairingDecision::kDeliver, d.kind);
  LONGS_EQUAL(0x3, d.camera_mask);
}

TEST(FramePairing, AFullQueueForcesTheDecision) {
  PairingHead heads[] = {head(40, 1), empty_head(), empty_head()};
  heads[0].queue_full = true;
  const PairingDecision d = decide_pairing(heads, 3, rules, 100 * kMs);
  LONGS_EQUAL(PairingDecision::kDiscard, d.kind);  // alone: below the two-camera minimum
  LONGS_EQUAL(0x1, d.camera_mask);
}

TEST(FramePairing, ALonelyFrameIsDiscardedAsUnpaired) {
  const PairingHead heads[] = {head(10, 1), head(40, 2), head(45, 2)};
  const PairingDecision d = decide_pairing(heads, 3, rules, 100 * kMs);
  LONGS_EQUAL(PairingDecision::kDiscard, d.kind);
  LONGS_EQUAL(0x1, d.camera_mask);
}

TEST(FramePairing, NothingWaitingMeansWait) {
  const PairingHead heads[] = {empty_head(), empty_head()};
  const PairingDecision d = decide_pairing(heads, 2, rules, 100 * kMs);
  LONGS_EQUAL(PairingDecision::kWait, d.kind);
  LONGS_EQUAL(-1, d.anchor);
}

TEST(FramePairing, SequenceModePairsEqualCountersWithATimestampCheck) {
  rules.mode = PairingMode::kSequence;
  // Equal sequence 5, but camera 2's frame is 20 ms away: fails the check, not in the set.
  const PairingHead heads[] = {head(40, 5), head(41, 5), head(60, 5)};
  PairingDecision d = decide_pairing(heads, 3, rules, 100 * kMs);
  LONGS_EQUAL(PairingDecision::kDeliver, d.kind);
  LONGS_EQUAL(0x3, d.camera_mask);
  // Timestamps close but counters differ: camera 1 lost frame 5.
  const PairingHead shifted[] = {head(40, 5), head(41, 6), head(42, 5)};
  d = decide_pairing(shifted, 3, rules, 100 * kMs);
  LONGS_EQUAL(0x5, d.camera_mask);
}

TEST(FramePairing, SequenceModeSurvivesCounterWrap) {
  rules.mode = PairingMode::kSequence;
  const PairingHead heads[] = {head(40, 0), head(8, 0xffffffffu), head(9, 0xffffffffu)};
  const PairingDecision d = decide_pairing(heads, 3, rules, 100 * kMs);
  LONGS_EQUAL(0x6, d.camera_mask);  // 0xffffffff precedes 0
}

TEST(FramePairing, ZeroConfiguredRulesTakeTheirDefaultsFromTheFrameInterval) {
  const std::uint64_t interval = 33 * kMs;
  const PairingRules rig = pairing_rules_with_defaults(PairingMode::kSequence, 0, 0, 0, 3, interval);
  CHECK(rig.mode == PairingMode::kSequence);
  UNSIGNED_LONGLONGS_EQUAL(interval / 2, rig.tolerance_ns);
  UNSIGNED_LONGLONGS_EQUAL(2 * interval, rig.partner_timeout_ns);
  LONGS_EQUAL(2, rig.min_cameras);
  LONGS_EQUAL(1, pairing_rules_with_defaults(PairingMode::kTimestamp, 0, 0, 0, 1, interval).min_cameras);
  // Configured values are kept as they are.
  const PairingRules set = pairing_rules_with_defaults(PairingMode::kTimestamp, 5 * kMs, 90 * kMs, 3, 3, interval);
  CHECK(set.mode == PairingMode::kTimestamp);
  UNSIGNED_LONGLONGS_EQUAL(5 * kMs, set.tolerance_ns);
  UNSIGNED_LONGLONGS_EQUAL(90 * kMs, set.partner_timeout_ns);
  LONGS_EQUAL(3, set.min_cameras);
}
