// Scenes for the reference methods: a slow motion of the model's own silhouette (exact truth) and
// a perturbed start, as the tracker tests use.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "moccd/track_output.hpp"
#include "moccd/tracking_method.hpp"
#include "synthetic_views.hpp"

namespace moccd {
namespace test {

constexpr double kFps = 25;

// The sanitizer build (host-debug, unoptimised) is some hundred times slower on these methods: it
// runs the tracking tests on a few frames and checks only what those frames can show (finite
// output, valid pose); the accuracy figures are checked in the optimised builds.
#ifdef NDEBUG
constexpr bool kOptimisedBuild = true;
#else
constexpr bool kOptimisedBuild = false;
#endif

inline std::uint64_t stamp(int frame) { return static_cast<std::uint64_t>(frame * 1e9 / kFps); }

// A slow lateral and turning motion: the elbow moves 2 mm and the hand turns 0.01 rad a frame
// (5 cm/s and 0.25 rad/s at 25 fps).
inline Phi slow_pose(int frame) {
  Phi phi = test_phi();
  phi[kP1x] += 0.002 * frame;
  phi[kP1y] += 0.001 * frame;
  phi[kBeta2] += 0.01 * frame;
  phi[kAlpha1] -= 0.004 * frame;
  return phi;
}

// A coarse initial pose: a few cm and degrees off, radii off by 5 mm.
inline Phi perturbed_start(const Phi& truth) {
  Phi init = truth;
  init[kP1x] += 0.03;
  init[kP1y] -= 0.02;
  init[kP1z] += 0.03;
  init[kAlpha1] += 0.06;
  init[kBeta2] -= 0.06;
  init[kR1] = truth[kR1] + 0.005;
  init[kR4] = truth[kR4] + 0.005;
  return init;
}

struct SlowSequence {
  Rig rig = make_test_rig(3);
  PersonDimensions person = test_person();
  std::vector<Phi> truth;
  std::vector<SyntheticViews> frames;
  explicit SlowSequence(int count) {
    truth.resize(static_cast<std::size_t>(count));
    frames.resize(static_cast<std::size_t>(count));
    for (int f = 0; f < count; ++f) {
      truth[static_cast<std::size_t>(f)] = slow_pose(f);
      ViewStyle style;
      style.seed = 200 + static_cast<std::uint32_t>(f);
      render_silhouettes(rig, person, truth[static_cast<std::size_t>(f)], style, frames[static_cast<std::size_t>(f)]);
    }
  }
};

// Grey images of one value (flat), for the no-NaN tests.
struct FlatViews {
  std::vector<std::uint16_t> pixels;
  ImageView views[capacity::kMaxCameras];
  FlatViews(const Rig& rig, std::uint16_t value) : pixels(640 * 480, value) {
    for (int c = 0; c < rig.camera_count; ++c) views[c] = ImageView{pixels.data(), 640, 480, 640, 255};
  }
};

inline bool output_finite(const TrackOutput& out) {
  bool finite = out.phi.allFinite() && out.phi_cov.allFinite() && out.points.p1.allFinite() &&
                out.points.p2.allFinite() && out.points.p3.allFinite() && std::isfinite(out.confirmation) &&
                std::isfinite(out.separation);
  for (const Mat3& m : out.point_cov) finite = finite && m.allFinite();
  return finite;
}

}  // namespace test
}  // namespace moccd
