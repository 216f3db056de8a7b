// The daemon's health rules on synthetic clocks: the stall alert (tracking stalled or camera
// lost, repeated once per stall period) and the watchdog's liveness of a thread.
#include <cstdint>

#include "daemon/health_rules.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::daemon;

namespace {
constexpr std::uint64_t kMs = 1000000ull;
constexpr std::uint64_t kStall = 500 * kMs;
constexpr std::uint64_t kStart = 1000000 * kMs;  // an arbitrary monotonic time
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
