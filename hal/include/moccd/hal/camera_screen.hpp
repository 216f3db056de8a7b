// The checks a frame set passes on its way from the capture source to the tracker, shared by the
// daemon's pipeline and the replay tests so both act alike. A camera is left out of the set (its
// view invalid, so the tracker sees it as missing and the state cannot be tracking) when its
// image is not delivered, when it was exposed apart from the others (frame_skew.hpp), when it
// repeats its previous image (frozen_frame.hpp), or when it has no spatial structure
// (image_structure.hpp). No heap.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/hal/capture.hpp"
#include "moccd/hal/frame_skew.hpp"
#include "moccd/hal/frozen_frame.hpp"
#include "moccd/hal/image_structure.hpp"
#include "moccd/image.hpp"

namespace moccd {
namespace hal {

struct CameraScreenConfig {
  bool detect_frozen = true;
  double min_tile_correlation = kDefaultMinTileCorrelation;  // 0: every image has structure
  std::uint64_t max_skew_ns = kDefaultMaxSkewNs;
};

struct ScreenedSet {
  ImageView images[capacity::kMaxCameras];  // invalid where the camera is left out
  std::uint64_t timestamp_ns = 0;  // the earliest camera kept (the set's own when none is)
  int kept = 0;
  int skewed = 0;        // present, but exposed apart from the others
  int frozen = 0;        // repeated its previous image
  int unstructured = 0;  // no tile with structure (noise, constant)
};

class CameraScreen {
 public:
  explicit CameraScreen(const CameraScreenConfig& config = CameraScreenConfig{}) : config_(config) {}
  void screen(const FrameSet& set, ScreenedSet& out);
  void reset() { frozen_.reset(); }
  const CameraScreenConfig& config() const { return config_; }

 private:
  CameraScreenConfig config_;
  FrozenFrameDetector frozen_;
};

}  // namespace hal
}  // namespace moccd
