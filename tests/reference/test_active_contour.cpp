// The 3D active contour reference method on the model's own silhouette: its energy has its
// minimum at the true pose, the fits follow a slow motion from a coarse start inside the
// three-filter framework, it is deterministic, and it stays finite on images without any edge.
#include <algorithm>
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "moccd/reference/active_contour_method.hpp"
#include "reference_fixtures.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

TEST_GROUP(ActiveContour) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

// Measured with the defaults: from a start 4.7 cm off, mean error 0.5 cm over frames 5 to 19,
// worst point 1.0 cm.
TEST(ActiveContour, TracksASlowMotionFromACoarseStart) {
  // The slow builds run two frames: enough for finite output and a valid pose, not for accuracy.
  const int frames = test_count(20, 2);
  const SilhouetteSequence seq = slow_sequence(frames);
  ActiveContourMethod ac{ActiveContourParams{}};
  const std::vector<TrackOutput> outputs = run_method(ac, seq, frames);
  double worst_late = 0, mean_late = 0;
  for (int f = 0; f < frames; ++f) {
    const TrackOutput& out = outputs[static_cast<std::size_t>(f)];
    CHECK_TRUE(out.pose_valid);
    CHECK_TRUE(out.state == TrackState::kTracking);
    CHECK_TRUE(output_finite(out));
    CHECK_TRUE(out.winner >= 0 && out.winner < 3);
    if (f >= 1) CHECK_TRUE(out.separation > 0.04);  // on the silhouette's edges (0.065 at the truth)
    const PointErrors e = point_errors(out.phi, seq.truth[static_cast<std::size_t>(f)], seq.person);
    if (f >= 5) {
      worst_late = std::max(worst_late, e.max());
      mean_late += (e.p1 + e.p2 + e.p3) / 3 / 15;
    }
  }
  if (kShortTests) return;
  std::printf("ac: frames 5-19 mean %.4f m, worst %.4f m\n", mean_late, worst_late);
  CHECK_TRUE(mean_late < 0.015);
  CHECK_TRUE(worst_late < 0.03);
}

// At the fine scale the energy is lowest at the true pose: every parameter moved by a few pixels'
// worth raises it. (At the coarse scale 2 cm of depth changes it by 0.03 %: that scale only
// brings the curve within reach of the fine one.)
TEST(ActiveContour, EnergyIsLowestAtTheTruePose) {
  const SilhouetteSequence seq = slow_sequence(1);
  ActiveContourMethod ac{ActiveContourParams{}};
  std::string error;
  CHECK_TRUE(ok(ac.init(seq.rig, seq.person, seq.truth[0], 0x7, error)));
  ac.set_images(seq.frames[0].views);
  const Phi steps = (Phi() << 0.01, 0.01, 0.02, 0.03, 0.03, 0.05, 0.05, 0.005, 0.005).finished();
  for (int scale = 1; scale < 2; ++scale) {
    const Real at_truth = ac.energy(seq.truth[0], scale, nullptr, nullptr, nullptr, nullptr, nullptr);
    for (int i = 0; i < kPhiDim; ++i) {
      for (int sign = -1; sign <= 1; sign += 2) {
        Phi moved = seq.truth[0];
        moved[i] += sign * steps[i];
        const Real e = ac.energy(moved, scale, nullptr, nullptr, nullptr, nullptr, nullptr);
        CHECK_TRUE(e > at_truth);
      }
    }
  }
  // A fit at the fine scale started at the truth stays there (measured: 4 mm). The whole
  // coarse-to-fine fit does not: the coarse scale narrows the fingers and the tip, which moves the
  // limb away in depth (measured: 3.6 cm at 6 px, 2.0 cm after the fine scale).
  const ActiveContourFit fine = ac.fit_at_scale(seq.truth[0], 1);
  CHECK_TRUE(fine.usable);
  CHECK_TRUE(point_errors(fine.phi, seq.truth[0], seq.person).max() < 0.008);
  const ActiveContourFit fit = ac.fit(seq.truth[0]);
  CHECK_TRUE(fit.usable);
  CHECK_TRUE(point_errors(fit.phi, seq.truth[0], seq.person).max() < 0.03);
}

TEST(ActiveContour, IsDeterministic) {
  const SilhouetteSequence seq = slow_sequence(2);
  ActiveContourMethod a{ActiveContourParams{}};
  ActiveContourMethod b{ActiveContourParams{}};
  const std::vector<TrackOutput> ra = run_method(a, seq, 2);
  const std::vector<TrackOutput> rb = run_method(b, seq, 2);
  for (int f = 0; f < 2; ++f) {
    for (int i = 0; i < kPhiDim; ++i) CHECK_TRUE(ra[static_cast<std::size_t>(f)].phi[i] == rb[static_cast<std::size_t>(f)].phi[i]);
    LONGS_EQUAL(ra[static_cast<std::size_t>(f)].winner, rb[static_cast<std::size_t>(f)].winner);
  }
}

// Flat images: no edge, the energy is the internal terms alone; cameras without images: no fit
// (state lost, no valid pose). Nothing is ever NaN, and the method picks the track up again.
TEST(ActiveContour, StaysFiniteOnFlatAndBlankImages) {
  const SilhouetteSequence seq = slow_sequence(1);
  FlatViews flat(seq.rig, 128);
  FlatViews black(seq.rig, 0);
  const ImageView blank[capacity::kMaxCameras] = {};
  ActiveContourMethod ac{ActiveContourParams{}};
  std::string error;
  CHECK_TRUE(ok(ac.init(seq.rig, seq.person, seq.truth[0], 0x7, error)));
  const ImageView* frames[] = {flat.views, black.views, blank, flat.views, blank, seq.frames[0].views};
  for (int f = 0; f < 6; ++f) {
    TrackOutput out;
    CHECK_TRUE(ok(ac.step(static_cast<std::uint64_t>(f), frame_stamp(f), frames[f], out)));
    CHECK_TRUE(output_finite(out));
    if (frames[f] == blank) {
      CHECK_FALSE(out.pose_valid);
      CHECK_TRUE(out.state == TrackState::kLost);
    } else if (f < 5) {
      DOUBLES_EQUAL(0, out.separation, 1e-12);
      CHECK_TRUE(point_errors(out.phi, seq.truth[0], seq.person).max() < 0.3);
    } else {
      CHECK_TRUE(out.pose_valid);
      CHECK_TRUE(point_errors(out.phi, seq.truth[0], seq.person).max() < 0.03);
    }
  }
}

TEST(ActiveContour, RefusesBadParametersAndRigs) {
  ActiveContourParams params;
  params.scale_count = 0;
  ActiveContourMethod none{params};
  ActiveContourMethod ac{ActiveContourParams{}};
  check_refuses_bad_input(none, ac);
  STRCMP_EQUAL("ac", make_active_contour_method(ActiveContourParams{})->name());
}
