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
  // Cameras of a set stamped further apart than this are left out (frame_skew.hpp). 0, the
  // default: the capture source's pairing tolerance (CaptureSource::pairing_tolerance_ns, half a
  // frame interval unless configured). Never tighter than that: a free-running camera that
  // reconnects out of phase with the others is paired anywhere within the pairing tolerance and
  // stays at that phase, so a tighter screen would leave it out for good (the daemon refuses such
  // a health.max_skew_ms). A fixed 20 ms did that below 25 fps.
  std::uint64_t max_skew_ns = 0;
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
  CameraScreen() = default;  // leaves out every camera stamped apart at all: assign one of the below
  // The screen of frame sets from a source that pairs within `pairing_tolerance_ns`; config()
  // then holds the skew tolerance in force.
  CameraScreen(const CameraScreenConfig& config, std::uint64_t pairing_tolerance_ns);
  CameraScreen(const CameraScreenConfig& config, const CaptureSource& source)
      : CameraScreen(config, source.pairing_tolerance_ns()) {}
  void screen(const FrameSet& set, ScreenedSet& out);
  void reset() { frozen_.reset(); }
  const CameraScreenConfig& config() const { return config_; }

 private:
  CameraScreenConfig config_;
  FrozenFrameDetector frozen_;
};

}  // namespace hal
}  // namespace moccd
