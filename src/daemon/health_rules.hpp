// The daemon's health decisions on plain values, so that they can be tested on synthetic clocks
// and frame sets: when the stream says tracking stalled or camera lost, and when a thread counts
// as alive for systemd's watchdog. The pipeline's threads store the times and presences; these
// rules read them.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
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

// When a camera missing from a frame set is alerted (kCameraLost). A camera that delivered and then
// is missing is alerted at once. After that it has to be in back_sets sets in a row before its
// next absence is alerted again: a camera that comes and goes (a loose contact; free-running
// cameras whose phases spread over the frame interval, which the pairing splits into sets of two)
// raises one alert, not one a set, each of which would have put a lost datagram into a stream of
// degraded poses. In between the poses say degraded on the cameras left and the status line counts
// the incomplete sets.
class CameraLossAlerts {
 public:
  explicit CameraLossAlerts(int back_sets) : back_sets_(back_sets < 1 ? 1 : back_sets) {}

  // One frame set: bit c of `present` is camera c delivered, of `used` camera c is the tracker's.
  // True when a camera of `used` is lost and due an alert.
  bool on_set(std::uint32_t present, std::uint32_t used) {
    bool alert = false;
    for (int c = 0; c < capacity::kMaxCameras; ++c) {
      if (!((used >> c) & 1u)) continue;
      Camera& camera = cameras_[c];
      if ((present >> c) & 1u) {
        if (camera.run < back_sets_) ++camera.run;
        // Before its first loss one set arms a camera, as it always did: an early death counts.
        if (camera.run >= (camera.lost_before ? back_sets_ : 1)) camera.armed = true;
      } else {
        if (camera.armed) {
          alert = true;
          camera.lost_before = true;
        }
        camera.armed = false;
        camera.run = 0;
      }
    }
    return alert;
  }

 private:
  struct Camera {
    int run = 0;               // sets in a row it was in, up to back_sets_
    bool armed = false;        // its next absence is alerted
    bool lost_before = false;  // alerted once: arming again takes back_sets_ sets in a row
  };
  int back_sets_;
  Camera cameras_[capacity::kMaxCameras];
};

}  // namespace daemon
}  // namespace moccd
