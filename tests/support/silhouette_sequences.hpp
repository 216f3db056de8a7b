// Motions of the test limb (synthetic_views.hpp) with exact truth, for the tests of whole tracking
// loops (tracker, reliability replays, reference methods): the pose of every frame, a coarse start
// as a user would give it, and the rendered views of every frame.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "synthetic_views.hpp"

namespace moccd {
namespace test {

inline constexpr double kSequenceFps = 25;

// Timestamp of a frame at kSequenceFps, in ns.
inline std::uint64_t frame_stamp(int frame) {
  return static_cast<std::uint64_t>(frame * 1e9 / kSequenceFps);
}

// Screw tightening: the hand turns back and forth about the forearm while the forearm sways a
// little; a reversal every 0.4 s with a smooth (sinusoidal) velocity profile.
inline Phi screw_pose(int frame) {
  const double t = frame / kSequenceFps;
  Phi phi = test_phi();
  phi[kBeta2] += 0.35 * std::sin(2 * M_PI * t / 0.8);
  phi[kAlpha2] += 0.15 * std::sin(2 * M_PI * t / 0.8);
  phi[kP1x] += 0.02 * std::sin(2 * M_PI * t / 1.6);
  return phi;
}

// A coarse initial pose for a truth near test_phi(): p1 3 to 4 cm and two angles 0.06 rad off,
// the radii 5 mm wider than test_phi()'s.
inline Phi coarse_start(const Phi& truth) {
  Phi init = truth;
  init[kP1x] += 0.03;
  init[kP1y] -= 0.02;
  init[kP1z] += 0.03;
  init[kAlpha1] += 0.06;
  init[kBeta2] -= 0.06;
  init[kR1] = 0.05;
  init[kR4] = 0.045;
  return init;
}

// `count` frames of `pose` on the three-camera test rig; frame f's noise has seed first_seed + f.
struct SilhouetteSequence {
  Rig rig = make_test_rig(3);
  PersonDimensions person = test_person();
  std::vector<Phi> truth;
  std::vector<SyntheticViews> frames;
  SilhouetteSequence(int count, Phi (*pose)(int), std::uint32_t first_seed) {
    truth.resize(static_cast<std::size_t>(count));
    frames.resize(static_cast<std::size_t>(count));
    for (std::size_t f = 0; f < truth.size(); ++f) {
      truth[f] = pose(static_cast<int>(f));
      ViewStyle style;
      style.seed = first_seed + static_cast<std::uint32_t>(f);
      render_silhouettes(rig, person, truth[f], style, frames[f]);
    }
  }
};

}  // namespace test
}  // namespace moccd
