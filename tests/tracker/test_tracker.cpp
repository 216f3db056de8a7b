// The whole tracking loop on sequences of the model's own silhouette with exact truth: a screw
// tightening motion with reversals, loss when the images go blank, recovery when they return.
#include <cfenv>
#include <cmath>
#include <vector>

#include "heap_counter.hpp"
#include "moccd/tracker.hpp"
#include "synthetic_views.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

namespace {

constexpr double kFps = 25;

// Screw tightening: the hand turns back and forth about the forearm while the forearm sways a
// little; a reversal every 0.4 s with a smooth (sinusoidal) velocity profile.
Phi screw_pose(int frame) {
  const double t = frame / kFps;
  Phi phi = test_phi();
  phi[kBeta2] += 0.35 * std::sin(2 * M_PI * t / 0.8);
  phi[kAlpha2] += 0.15 * std::sin(2 * M_PI * t / 0.8);
  phi[kP1x] += 0.02 * std::sin(2 * M_PI * t / 1.6);
  return phi;
}

struct Sequence {
  Rig rig = make_test_rig(3);
  PersonDimensions person = test_person();
  std::vector<Phi> truth;
  std::vector<SyntheticViews> frames;
  explicit Sequence(int count) {
    truth.resize(count);
    frames.resize(count);
    for (int f = 0; f < count; ++f) {
      truth[f] = screw_pose(f);
      ViewStyle style;
      style.seed = 100 + f;
      render_silhouettes(rig, person, truth[f], style, frames[f]);
    }
  }
};

Phi coarse_init(const Phi& truth) {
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

std::uint64_t stamp(int frame) { return static_cast<std::uint64_t>(frame * 1e9 / kFps); }

}  // namespace

TEST_GROUP(TrackerLoop) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

TEST(TrackerLoop, TracksAScrewMotionThroughItsReversals) {
  const int frames = test_count(40, 20);  // four reversals, two in the slow builds
  Sequence seq(frames);
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(TrackerConfig{}, seq.rig, seq.person, coarse_init(seq.truth[0]), error)));
  double worst = 0;
  for (int f = 0; f < frames; ++f) {
    TrackOutput out;
    CHECK_TRUE(ok(tracker.step(f, stamp(f), seq.frames[f].views, out)));
    CHECK_TRUE(out.state == TrackState::kTracking);
    CHECK_TRUE(out.pose_valid);
    const PointErrors e = point_errors(out.phi, seq.truth[f], seq.person);
    worst = std::max(worst, e.max());
  }
  // Model-own silhouettes: every frame within a centimetre, through every reversal.
  CHECK_TRUE(worst < 0.01);
}

TEST(TrackerLoop, TurnsLostAtOnceWhenTheImagesGoBlankAndRecovers) {
  Sequence seq(30);
  SyntheticViews blank;
  ViewStyle flat;
  flat.limb = flat.background;
  render_silhouettes(seq.rig, seq.person, seq.truth[0], flat, blank);
  TrackerConfig config;
  config.reinitialisation = Reinitialisation::kLastGood;
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(config, seq.rig, seq.person, coarse_init(seq.truth[0]), error)));
  int first_lost = -1, recovered = -1;
  for (int f = 0; f < 30; ++f) {
    const bool covered = f >= 10 && f < 16;
    TrackOutput out;
    tracker.step(f, stamp(f), covered ? blank.views : seq.frames[f].views, out);
    if (covered) {
      CHECK_FALSE(out.pose_valid);
      CHECK_TRUE(out.state == TrackState::kLost);
      if (first_lost < 0) first_lost = f;
    } else if (f >= 16 && recovered < 0 && out.state == TrackState::kTracking) {
      recovered = f;
    }
    if (out.pose_valid) {
      CHECK_TRUE(point_errors(out.phi, seq.truth[f], seq.person).max() < 0.02);
    }
  }
  LONGS_EQUAL(10, first_lost);  // lost in the first covered frame
  // Recovery from the last good pose within two frames of the images' return.
  CHECK_TRUE(recovered >= 16 && recovered <= 17);
}

TEST(TrackerLoop, AMissingCameraDegradesButKeepsThePose) {
  Sequence seq(12);
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(TrackerConfig{}, seq.rig, seq.person, coarse_init(seq.truth[0]), error)));
  for (int f = 0; f < 12; ++f) {
    ImageView views[3] = {seq.frames[f].views[0], seq.frames[f].views[1], seq.frames[f].views[2]};
    if (f >= 6) views[1] = ImageView{};
    TrackOutput out;
    tracker.step(f, stamp(f), views, out);
    if (f >= 6) {
      CHECK_TRUE(out.state == TrackState::kDegraded);
      CHECK_TRUE(out.pose_valid);
      LONGS_EQUAL(0b101, out.camera_mask);
    }
  }
}

TEST(TrackerLoop, ZeroHeapOverManyFrames) {
  Sequence seq(8);
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(TrackerConfig{}, seq.rig, seq.person, coarse_init(seq.truth[0]), error)));
  TrackOutput out;
  tracker.step(0, stamp(0), seq.frames[0].views, out);
  HeapCounter heap;
  for (int f = 1; f < test_count(200, 40); ++f) tracker.step(f, stamp(f), seq.frames[f % 8].views, out);
  LONGS_EQUAL(0, heap.allocations());
}

TEST(TrackerLoop, RejectsABadConfiguration) {
  Sequence seq(1);
  Tracker tracker;
  Message error;
  TrackerConfig twice;
  twice.models[1] = twice.models[0];
  CHECK_TRUE(tracker.init(twice, seq.rig, seq.person, test_phi(), error) == Status::kInvalidArgument);
  TrackerConfig none;
  none.camera_mask = 0;
  CHECK_TRUE(tracker.init(none, seq.rig, seq.person, test_phi(), error) == Status::kInvalidArgument);
}
