#include "moccd/hal/camera_screen.hpp"

namespace moccd {
namespace hal {

CameraScreen::CameraScreen(const CameraScreenConfig& config, std::uint64_t pairing_tolerance_ns)
    : config_(config) {
  if (config_.max_skew_ns == 0) config_.max_skew_ns = pairing_tolerance_ns;
}

void CameraScreen::screen(const FrameSet& set, ScreenedSet& out) {
  out = ScreenedSet{};
  const SimultaneousCameras in_time = simultaneous_cameras(set, config_.max_skew_ns);
  out.timestamp_ns = in_time.mask != 0 ? in_time.timestamp_ns : set.timestamp_ns;
  const int cameras = set.camera_count < capacity::kMaxCameras ? set.camera_count : capacity::kMaxCameras;
  for (int c = 0; c < cameras; ++c) {
    const ImageView image = set.cameras[c].present ? set.cameras[c].image : ImageView{};
    // Every camera goes through the frozen check, so that it compares consecutive images.
    const bool repeated = config_.detect_frozen && frozen_.repeated(c, image);
    if (!image.valid()) continue;
    if (((in_time.mask >> c) & 1u) == 0) {
      ++out.skewed;
    } else if (repeated) {
      ++out.frozen;
    } else if (config_.min_tile_correlation > 0 && !has_structure(image, config_.min_tile_correlation)) {
      ++out.unstructured;
    } else {
      out.images[c] = image;
      ++out.kept;
    }
  }
}

}  // namespace hal
}  // namespace moccd
