// The daemon's health decisions on plain monotonic times, so that they can be tested on synthetic
// clocks: when the stream says tracking stalled or camera lost, and when a thread counts as alive
// for systemd's watchdog. The pipeline's threads store the times; these rules read them.
#pragma once

#include <cstdint>

#include "moccd/pose_stream.hpp"

namespace moccd {
namespace daemon {

// A thread that last turned (looked for work or finished an item) at turn_ns is alive at now_ns
// when that is less than limit_ns ago. Written as turn + limit > now: a turn stored by another
// thread after now_ns was read is recent, not an unsigned wrap.
constexpr bool turned_within(std::uint64_t turn_ns, std::uint64_t now_ns, std::uint64_t limit_ns) {
  return turn_ns + limit_ns > now_ns;
}

// The alert due at now_ns, or kNone. Due when there has been no tracking result for longer than
// stall_ns, and again every stall_ns while that lasts. No frame set arriving within stall_ns
// either means the cameras are gone (kCameraLost); sets arriving without results, the tracker is
// stuck (kTrackingStalled). last_result_ns and last_alert_ns are the output thread's own (never
// after now_ns); last_arrival_ns comes from the capture thread, hence the wrap-free comparison.
constexpr StreamAlert stall_alert(std::uint64_t now_ns, std::uint64_t last_result_ns,
                                  std::uint64_t last_alert_ns, std::uint64_t last_arrival_ns,
                                  std::uint64_t stall_ns) {
  if (now_ns - last_result_ns <= stall_ns || now_ns - last_alert_ns <= stall_ns) return StreamAlert::kNone;
  return last_arrival_ns + stall_ns < now_ns ? StreamAlert::kCameraLost : StreamAlert::kTrackingStalled;
}

}  // namespace daemon
}  // namespace moccd
