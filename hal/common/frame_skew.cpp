#include "moccd/hal/frame_skew.hpp"

namespace moccd {
namespace hal {

SimultaneousCameras simultaneous_cameras(const FrameSet& set, std::uint64_t max_skew_ns) {
  SimultaneousCameras best;
  int best_count = 0;
  const int cameras = set.camera_count < capacity::kMaxCameras ? set.camera_count : capacity::kMaxCameras;
  for (int start = 0; start < cameras; ++start) {
    if (!set.cameras[start].present) continue;
    const std::uint64_t t0 = set.cameras[start].timestamp_ns;
    std::uint32_t mask = 0;
    int count = 0;
    for (int c = 0; c < cameras; ++c) {
      const CameraFrame& frame = set.cameras[c];
      if (frame.present && frame.timestamp_ns >= t0 && frame.timestamp_ns - t0 <= max_skew_ns) {
        mask |= 1u << c;
        ++count;
      }
    }
    if (count > best_count || (count == best_count && t0 < best.timestamp_ns)) {
      best_count = count;
      best.mask = mask;
      best.timestamp_ns = t0;
    }
  }
  return best;
}

}  // namespace hal
}  // namespace moccd
