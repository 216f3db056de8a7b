// The daemon's health rules on synthetic clocks and frame sets: the stall alert (tracking stalled
// or camera lost, repeated once per stall period), the watchdog's liveness of a thread and the
// camera_lost alert of a camera missing from a set (once per loss).
#include <cstdint>

#include "daemon/health_rules.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::daemon;

namespace {
constexpr std::uint64_t kMs = 1000000ull;
constexpr std::uint64_t kStall = 500 * kMs;
constexpr std::uint64_t kStart = 1000000 * kMs;  // an arbitrary monotonic time
constexpr std::uint32_t kAll = 0b111, kUsedAll = 0xFF;
constexpr int kBackSets = 30;

// Alerts given for `sets` sets of presence mask `present`.
int alerts_for(CameraLossAlerts& rule, std::uint32_t present, int sets, std::uint32_t used = kUsedAll) {
  int alerts = 0;
  for (int i = 0; i < sets; ++i) alerts += rule.on_set(present, used) ? 1 : 0;
  return alerts;
}

// Alerts given for `sets` sets whose presence masks cycle through `masks`.
template <int N>
int alerts_cycling(CameraLossAlerts& rule, const std::uint32_t (&masks)[N], int sets) {
  int alerts = 0;
  for (int i = 0; i < sets; ++i) alerts += rule.on_set(masks[i % N], kUsedAll) ? 1 : 0;
  return alerts;
}
}  // namespace

TEST_GROUP(HealthRules) {};

TEST(HealthRules, AThreadIsAliveUntilItHasNotTurnedForTheLimit) {
  CHECK_TRUE(turned_within(kStart, kStart, kStall));
  CHECK_TRUE(turned_within(kStart, kStart + kStall - 1, kStall));
  CHECK_FALSE(turned_within(kStart, kStart + kStall, kStall));
  CHECK_FALSE(turned_within(kStart, kStart + 60000 * kMs, kStall));
  // A turn stored after the reader took its time is recent, not 2^64 ns old.
  CHECK_TRUE(turned_within(kStart + 3, kStart, kStall));
}

TEST(HealthRules, NoAlertWhileResultsComeWithinTheStallTimeout) {
  CHECK_TRUE(stall_alert(kStart + kStall, kStart, 0, kStart, kStall) == StreamAlert::kNone);
  CHECK_TRUE(stall_alert(kStart + kStall, kStart, 0, 0, kStall) == StreamAlert::kNone);
}

TEST(HealthRules, FramesArrivingWithoutResultsIsATrackingStall) {
  const std::uint64_t now = kStart + kStall + 1;
  CHECK_TRUE(stall_alert(now, kStart, 0, now - kMs, kStall) == StreamAlert::kTrackingStalled);
  // The capture thread stored its arrival after `now` was read: still arriving, not a wrap.
  CHECK_TRUE(stall_alert(now, kStart, 0, now + kMs, kStall) == StreamAlert::kTrackingStalled);
}

TEST(HealthRules, NoFramesArrivingEitherIsACameraLost) {
  const std::uint64_t now = kStart + kStall + 1;
  CHECK_TRUE(stall_alert(now, kStart, 0, kStart, kStall) == StreamAlert::kCameraLost);
  CHECK_TRUE(stall_alert(now, kStart, 0, now - kStall - 1, kStall) == StreamAlert::kCameraLost);
  CHECK_TRUE(stall_alert(now, kStart, 0, now - kStall, kStall) == StreamAlert::kTrackingStalled);
}

TEST(HealthRules, AStallIsRepeatedOncePerStallPeriodWhileItLasts) {
  // The output thread looks every millisecond for 5 s after the last result; frames keep arriving.
  std::uint64_t last_alert = 0;
  int alerts = 0;
  std::uint64_t first = 0;
  for (std::uint64_t now = kStart; now <= kStart + 5000 * kMs; now += kMs) {
    const StreamAlert a = stall_alert(now, kStart, last_alert, now, kStall);
    if (a == StreamAlert::kNone) continue;
    CHECK_TRUE(a == StreamAlert::kTrackingStalled);
    if (alerts == 0) first = now;
    CHECK_TRUE(alerts == 0 || now - last_alert == kStall + kMs);  // the first look past the period
    last_alert = now;
    ++alerts;
  }
  UNSIGNED_LONGLONGS_EQUAL(kStart + kStall + kMs, first);  // the first look past the timeout
  LONGS_EQUAL(9, alerts);  // at 501, 1002, ... 4509 ms
}

TEST(HealthRules, ACameraThatDeliveredAndIsMissingIsAlertedOnceAtItsFirstMissingSet) {
  CameraLossAlerts rule(kBackSets);
  LONGS_EQUAL(0, alerts_for(rule, kAll, 100));
  CHECK_TRUE(rule.on_set(0b101, kUsedAll));
  // Gone for good: no second alert (the stall rule covers a source that delivers nothing).
  LONGS_EQUAL(0, alerts_for(rule, 0b101, 1000));
}

TEST(HealthRules, ACameraThatDiesAfterItsFirstSetIsAlerted) {
  CameraLossAlerts rule(kBackSets);
  CHECK_FALSE(rule.on_set(kAll, kUsedAll));
  CHECK_TRUE(rule.on_set(0b011, kUsedAll));
}

TEST(HealthRules, ACameraNeverSeenOrNotUsedIsNotAlerted) {
  CameraLossAlerts rule(kBackSets);
  LONGS_EQUAL(0, alerts_for(rule, 0b011, 50));  // camera 2 never delivered
  CameraLossAlerts two_cameras(kBackSets);
  LONGS_EQUAL(0, alerts_for(two_cameras, kAll, 50, 0b011));
  LONGS_EQUAL(0, alerts_for(two_cameras, 0b011, 50, 0b011));  // camera 2 is not the tracker's
  CHECK_TRUE(two_cameras.on_set(0b010, 0b011));
}

TEST(HealthRules, ACameraLostAgainIsAlertedOnlyAfterBackSetsInARow) {
  CameraLossAlerts rule(kBackSets);
  alerts_for(rule, kAll, 10);
  CHECK_TRUE(rule.on_set(0b110, kUsedAll));
  // Back for one set fewer than needed, then missing: still the same loss.
  LONGS_EQUAL(0, alerts_for(rule, kAll, kBackSets - 1));
  CHECK_FALSE(rule.on_set(0b110, kUsedAll));
  // Back for exactly back_sets: the next absence is a new loss.
  LONGS_EQUAL(0, alerts_for(rule, kAll, kBackSets));
  CHECK_TRUE(rule.on_set(0b110, kUsedAll));
}

TEST(HealthRules, CamerasThatTakeTurnsAreAlertedOnceEach) {
  // Three free-running cameras whose phases the pairing splits into sets of two, as one VM run of
  // scripts/vm-capture-test.sh showed: {0,2}, {0,1}, {1,2} for 36 s, 148 alerts before this rule.
  CameraLossAlerts rule(kBackSets);
  alerts_for(rule, kAll, 10);
  const std::uint32_t turns[] = {0b101, 0b011, 0b110};
  int alerts = alerts_cycling(rule, turns, 3 * 360);
  LONGS_EQUAL(3, alerts);  // camera 1, 2, 0 at their first miss
  // A full set now and then does not re-arm them; a steady second does.
  for (int i = 0; i < 100; ++i) alerts += rule.on_set(i % 10 == 0 ? kAll : turns[i % 3], kUsedAll) ? 1 : 0;
  LONGS_EQUAL(3, alerts);
  alerts_for(rule, kAll, kBackSets);
  LONGS_EQUAL(1, alerts_for(rule, 0b011, 1));
}

TEST(HealthRules, BackSetsOfOneAlertsEveryNewAbsenceAsBefore) {
  CameraLossAlerts rule(1);
  LONGS_EQUAL(0, alerts_for(rule, kAll, 3));
  const std::uint32_t flicker[] = {0b011, kAll};
  LONGS_EQUAL(10, alerts_cycling(rule, flicker, 20));
}
