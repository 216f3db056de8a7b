// Scenes for the reference methods: a slow motion of the model's own silhouette (exact truth),
// started from the coarse start of the tracker tests, and the loop that runs a method over it.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "moccd/track_output.hpp"
#include "moccd/tracking_method.hpp"
#include "silhouette_sequences.hpp"

#include <CppUTest/TestHarness.h>

namespace moccd {
namespace test {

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

// `count` frames of slow_pose().
inline SilhouetteSequence slow_sequence(int count) { return SilhouetteSequence(count, slow_pose, 200); }

// Runs `method` from coarse_start() over the first `frames` frames of `seq`, one output a frame;
// prints the median time of a step over 10 frames or more.
inline std::vector<TrackOutput> run_method(TrackingMethod& method, const SilhouetteSequence& seq,
                                           int frames) {
  std::string error;
  CHECK_TRUE(ok(method.init(seq.rig, seq.person, coarse_start(seq.truth[0]), 0x7, error)));
  std::vector<TrackOutput> outputs;
  std::vector<double> step_ms, cpu_ms;
  for (int f = 0; f < frames; ++f) {
    TrackOutput out;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    CHECK_TRUE(ok(method.step(static_cast<std::uint64_t>(f), frame_stamp(f), seq.frames[static_cast<std::size_t>(f)].views, out)));
    cpu_ms.push_back(1000.0 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    step_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    outputs.push_back(out);
  }
  std::sort(step_ms.begin(), step_ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  if (frames >= 10) std::printf("%s: median step %.1f ms wall, %.1f ms cpu (all threads) over %d frames\n", method.name(),
              step_ms[step_ms.size() / 2], cpu_ms[cpu_ms.size() / 2], frames);
  return outputs;
}

// What every reference method refuses: at init parameters out of range (`with_bad_params`) and a
// camera mask enabling none of the rig's cameras; a step of a method never initialised.
inline void check_refuses_bad_input(TrackingMethod& with_bad_params, TrackingMethod& method) {
  const Rig rig = make_test_rig(3);
  std::string error;
  CHECK_TRUE(with_bad_params.init(rig, test_person(), test_phi(), 0x7, error) == Status::kInvalidArgument);
  CHECK_TRUE(method.init(rig, test_person(), test_phi(), 0x0, error) == Status::kInvalidArgument);
  TrackOutput out;
  const ImageView blank[capacity::kMaxCameras] = {};
  CHECK_TRUE(method.step(0, 0, blank, out) == Status::kInvalidArgument);  // never initialised
}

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
