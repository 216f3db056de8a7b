// One tracker step on fuzzed images, from a tracker that is tracking: a small three-camera rig
// (160x120), the bank of three filters (16 samples per camera, at most 6 iterations) after three
// frames of the model's own silhouette, then one frame whose images, cameras present, sample range
// and timestamp come from the input.
// Input: byte 0: bits 0-2 the cameras that deliver an image, bit 3 tile the pixel bytes over the
// images (else they overwrite the silhouette images from the top); bytes 1-2 the images' max_value
// (little-endian, 0 taken as 255); bytes 3-6 the time since the last frame in microseconds; bit 7
// of byte 0 makes that time negative (out of order); the rest: samples (two bytes each when
// max_value > 255), reduced modulo max_value + 1 as a HAL delivers them.
// Invariants: the step returns, a valid pose is never reported with state lost, every reported
// number is finite, and the cameras reported as delivering are the ones that did.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "fuzz_checks.hpp"
#include "moccd/tracker.hpp"
#include "synthetic_views.hpp"

namespace {

using namespace moccd;

constexpr int kWidth = 160;
constexpr int kHeight = 120;
constexpr int kCameras = 3;
constexpr std::uint64_t kFramePeriodNs = 40000000;

Rig small_rig() {
  Rig rig = test::make_test_rig(kCameras);
  for (int c = 0; c < kCameras; ++c) {
    CameraIntrinsics in = rig.cameras[c].intrinsics();
    in.width = kWidth;
    in.height = kHeight;
    in.fx = in.fy = 125;
    in.cx = (kWidth - 1) / 2.0;
    in.cy = (kHeight - 1) / 2.0;
    Message error;
    if (!ok(rig.cameras[c].init(in, rig.cameras[c].T_cam_world(), error))) fuzz::broken(error.c_str());
  }
  return rig;
}

struct Setup {
  Rig rig = small_rig();
  PersonDimensions person = test::test_person();
  test::SyntheticViews views;
  Tracker tracking;  // after the warm-up frames; every input starts from a copy
  std::uint64_t next_frame = 3;
  std::uint64_t last_ns = 2 * kFramePeriodNs;

  Setup() {
    test::render_silhouettes(rig, person, test::test_phi(), test::ViewStyle{}, views);
    // Fewer contour samples and iterations than the defaults (48, 20): the same code paths at a
    // fraction of the cost, so that the sanitized build runs more than a few inputs per second.
    TrackerConfig config;
    config.moccd.samples_per_camera = 16;
    config.moccd.max_iterations = 6;
    Message error;
    if (!ok(tracking.init(config, rig, person, test::test_phi(), error))) fuzz::broken(error.c_str());
    for (std::uint64_t f = 0; f < next_frame; ++f) {
      TrackOutput out;
      tracking.step(f, f * kFramePeriodNs, views.views, out);
    }
  }
};

Setup* setup = nullptr;
Tracker* tracker = nullptr;
std::uint16_t pixels[kCameras][kWidth * kHeight];

bool finite_output(const TrackOutput& out) {
  if (!out.phi.allFinite() || !out.phi_cov.allFinite()) return false;
  if (!out.points.p1.allFinite() || !out.points.p2.allFinite() || !out.points.p3.allFinite()) return false;
  for (const Mat3& m : out.point_cov) {
    if (!m.allFinite()) return false;
  }
  return std::isfinite(out.confirmation) && std::isfinite(out.separation) &&
         std::isfinite(out.prediction_distance);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setup = new Setup;
  tracker = new Tracker;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 7) return 0;
  const unsigned present = data[0] & 0x7u;
  const bool tile = (data[0] & 0x8u) != 0;
  const bool backwards = (data[0] & 0x80u) != 0;
  unsigned max_value = data[1] | (data[2] << 8);
  if (max_value == 0) max_value = 255;
  const std::uint64_t dt_ns = 1000ull * (data[3] | (data[4] << 8) | (data[5] << 16) |
                                         (static_cast<std::uint64_t>(data[6]) << 24));
  const std::uint8_t* samples = data + 7;
  const std::size_t sample_bytes = size - 7;
  const std::size_t bytes_per_sample = max_value > 255 ? 2 : 1;
  const std::size_t count = sample_bytes / bytes_per_sample;

  ImageView views[kCameras];
  std::size_t next = 0;
  for (int c = 0; c < kCameras; ++c) {
    std::memcpy(pixels[c], setup->views.views[c].pixels, sizeof pixels[c]);
    for (int i = 0; i < kWidth * kHeight && count > 0; ++i) {
      if (next >= count) {
        if (!tile) break;
        next = 0;
      }
      const std::uint8_t* s = samples + next * bytes_per_sample;
      const unsigned v = bytes_per_sample == 2 ? (s[0] | (s[1] << 8)) : s[0];
      pixels[c][i] = static_cast<std::uint16_t>(v % (max_value + 1));
      ++next;
    }
    if (present & (1u << c))
      views[c] = ImageView{pixels[c], kWidth, kHeight, kWidth, static_cast<std::uint16_t>(max_value)};
  }

  *tracker = setup->tracking;
  const std::uint64_t stamp = backwards ? (dt_ns > setup->last_ns ? 0 : setup->last_ns - dt_ns)
                                        : setup->last_ns + dt_ns;
  TrackOutput out;
  tracker->step(setup->next_frame, stamp, views, out);
  if (out.pose_valid && out.state == TrackState::kLost) fuzz::broken("valid pose with state lost");
  if (!finite_output(out)) fuzz::broken("a reported number is not finite");
  if ((out.camera_mask & ~present) != 0) fuzz::broken("a camera reported that delivered nothing");
  if (out.cameras_used > kCameras) fuzz::broken("cameras used");
  return 0;
}
