// The whole tracking loop on sequences of the model's own silhouette with exact truth: a screw
// tightening motion with reversals, loss when the images go blank, recovery when they return.
#include <cfenv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "heap_counter.hpp"
#include "moccd/angles.hpp"
#include "moccd/tracker.hpp"
#include "silhouette_sequences.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

TEST_GROUP(TrackerLoop) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

TEST(TrackerLoop, TracksAScrewMotionThroughItsReversals) {
  const int frames = test_count(40, 20);  // four reversals, two in the slow builds
  SilhouetteSequence seq(frames, screw_pose, 100);
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(TrackerConfig{}, seq.rig, seq.person, coarse_start(seq.truth[0]), error)));
  double worst = 0;
  for (int f = 0; f < frames; ++f) {
    TrackOutput out;
    CHECK_TRUE(ok(tracker.step(f, frame_stamp(f), seq.frames[f].views, out)));
    CHECK_TRUE(out.state == TrackState::kTracking);
    CHECK_TRUE(out.pose_valid);
    const PointErrors e = point_errors(out.phi, seq.truth[f], seq.person);
    worst = std::max(worst, e.max());
  }
  // Model-own silhouettes: every frame within a centimetre, through every reversal.
  CHECK_TRUE(worst < 0.01);
}

TEST(TrackerLoop, TurnsLostAtOnceWhenTheImagesGoBlankAndRecovers) {
  SilhouetteSequence seq(30, screw_pose, 100);
  SyntheticViews blank;
  ViewStyle flat;
  flat.limb = flat.background;
  render_silhouettes(seq.rig, seq.person, seq.truth[0], flat, blank);
  TrackerConfig config;
  config.reinitialisation = Reinitialisation::kLastGood;
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(config, seq.rig, seq.person, coarse_start(seq.truth[0]), error)));
  int first_lost = -1, recovered = -1;
  for (int f = 0; f < 30; ++f) {
    const bool covered = f >= 10 && f < 16;
    TrackOutput out;
    tracker.step(f, frame_stamp(f), covered ? blank.views : seq.frames[f].views, out);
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
  SilhouetteSequence seq(12, screw_pose, 100);
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(TrackerConfig{}, seq.rig, seq.person, coarse_start(seq.truth[0]), error)));
  for (int f = 0; f < 12; ++f) {
    ImageView views[3] = {seq.frames[f].views[0], seq.frames[f].views[1], seq.frames[f].views[2]};
    if (f >= 6) views[1] = ImageView{};
    TrackOutput out;
    tracker.step(f, frame_stamp(f), views, out);
    if (f >= 6) {
      CHECK_TRUE(out.state == TrackState::kDegraded);
      CHECK_TRUE(out.pose_valid);
      LONGS_EQUAL(0b101, out.camera_mask);
    }
  }
}

TEST(TrackerLoop, ZeroHeapOverManyFrames) {
  SilhouetteSequence seq(8, screw_pose, 100);
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(TrackerConfig{}, seq.rig, seq.person, coarse_start(seq.truth[0]), error)));
  TrackOutput out;
  tracker.step(0, frame_stamp(0), seq.frames[0].views, out);
  HeapCounter heap;
  for (int f = 1; f < test_count(200, 40); ++f) tracker.step(f, frame_stamp(f), seq.frames[f % 8].views, out);
  LONGS_EQUAL(0, heap.allocations());
}

TEST(TrackerLoop, RejectsABadConfiguration) {
  SilhouetteSequence seq(1, screw_pose, 100);
  Tracker tracker;
  Message error;
  TrackerConfig twice;
  twice.models[1] = twice.models[0];
  CHECK_TRUE(tracker.init(twice, seq.rig, seq.person, test_phi(), error) == Status::kInvalidArgument);
  TrackerConfig none;
  none.camera_mask = 0;
  CHECK_TRUE(tracker.init(none, seq.rig, seq.person, test_phi(), error) == Status::kInvalidArgument);
  for (const Real interval : {Real(-1), std::numeric_limits<Real>::quiet_NaN(), std::numeric_limits<Real>::infinity()}) {
    TrackerConfig bad_interval;
    bad_interval.prior_frame_interval = interval;
    CHECK_TRUE(tracker.init(bad_interval, seq.rig, seq.person, test_phi(), error) == Status::kInvalidArgument);
    STRCMP_CONTAINS("prior_frame_interval", error.c_str());
  }
}

// A prediction half the interval ahead is off by a quarter (a dt^2 / 2): the prior's position and
// angle parts narrow so, the radii keep theirs, and nothing widens past prior_sigma.
TEST(TrackerLoop, ThePriorNarrowsWithTheSquareOfAShorterFrameInterval) {
  const Phi sigma = per_parameter(kinematic_defaults::kPredictionSpread);
  const Real at15 = 1.0 / 15.0;
  const Phi at30 = prior_sigma_at(sigma, at15, 1.0 / 30.0);
  for (int k = 0; k < kR1; ++k) DOUBLES_EQUAL(0.25 * sigma[k], at30[k], 1e-15);
  for (int k = kR1; k < kPhiDim; ++k) DOUBLES_EQUAL(sigma[k], at30[k], 0);
  CHECK_TRUE(prior_sigma_at(sigma, at15, at15) == sigma);
  CHECK_TRUE(prior_sigma_at(sigma, at15, 2 * at15) == sigma);  // a dropped frame: not wider
  CHECK_TRUE(prior_sigma_at(sigma, 0, 1.0 / 30.0) == sigma);    // 0: constant, as in the paper

  // The tracker uses it with the interval of its timestamps, the same for every instance.
  SilhouetteSequence seq(3, screw_pose, 100);
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(TrackerConfig{}, seq.rig, seq.person, coarse_start(seq.truth[0]), error)));
  TrackOutput out;
  const std::uint64_t interval_ns = 1000000000ull / 30;
  for (int f = 0; f < 3; ++f) CHECK_TRUE(ok(tracker.step(f, f * interval_ns, seq.frames[f].views, out)));
  const Phi expected = prior_sigma_at(sigma, at15, static_cast<Real>(interval_ns) * 1e-9);
  for (int i = 0; i < tracker.instance_count(); ++i) {
    const Phi used = tracker.start_cov_of(i).diagonal().cwiseSqrt();
    for (int k = 0; k < kPhiDim; ++k) DOUBLES_EQUAL(expected[k], used[k], 1e-12 * expected[k]);
  }
}

namespace {
// Covers the hand in every camera with a disc of background grey, as an object in front of it
// would: about half of the contour then has no edge, so the fits are weak.
void cover_hand(const Rig& rig, const PersonDimensions& person, const Phi& truth, SyntheticViews& views) {
  const LimbPoints points = limb_points(truth, person);
  for (int c = 0; c < views.camera_count; ++c) {
    Vec2 wrist, tip;
    rig.cameras[c].project(points.p2, &wrist);
    rig.cameras[c].project(points.p3, &tip);
    const Vec2 centre = 0.5 * (wrist + tip);
    const double radius = 0.8 * (tip - wrist).norm();
    const ImageView& v = views.views[c];
    for (int y = 0; y < v.height; ++y) {
      for (int x = 0; x < v.width; ++x) {
        if ((Vec2(x, y) - centre).norm() < radius) {
          views.pixels[c][static_cast<std::size_t>(y * v.stride + x)] = static_cast<std::uint16_t>(ViewStyle{}.background);
        }
      }
    }
  }
}
}  // namespace

TEST(TrackerLoop, WeakFitsKeepThePoseValidOnlyForALimitedTime) {
  // Clean frames; the hand covered (the fits weaken and drift), with three blank frames in the
  // middle (the fits fail and the bank re-initialises); clean again.
  const int first_covered = 5, first_blank = 18, first_clean = 23, frames = 36;
  SilhouetteSequence seq(frames, screw_pose, 100);
  SyntheticViews blank;
  ViewStyle flat;
  flat.limb = flat.background;
  render_silhouettes(seq.rig, seq.person, seq.truth[0], flat, blank);
  for (int f = first_covered; f < first_clean; ++f) cover_hand(seq.rig, seq.person, seq.truth[f], seq.frames[f]);
  TrackerConfig config;
  // The covered fits confirm 0.42 to 0.46 of the contour: weak (below 0.6), and acceptable with a
  // margin that no rounding moves.
  config.degraded_confirmation = 0.2;
  // Frames at 25 fps: the weak fits of the first 0.5 s (12 frames) are valid, the rest are not.
  const int valid_weak_frames = static_cast<int>(config.max_weak_seconds * kSequenceFps + 1e-9);
  LONGS_EQUAL(12, valid_weak_frames);
  Tracker tracker;
  Message error;
  CHECK_TRUE(ok(tracker.init(config, seq.rig, seq.person, coarse_start(seq.truth[0]), error)));
  int back_within_1cm = -1;  // the first frame after the cover from which every fit is within 1 cm
  for (int f = 0; f < frames; ++f) {
    const bool blanked = f >= first_blank && f < first_clean - 2;
    TrackOutput out;
    CHECK_TRUE(ok(tracker.step(f, frame_stamp(f), blanked ? blank.views : seq.frames[f].views, out)));
    const double e = point_errors(out.phi, seq.truth[f], seq.person).max();
    const std::string where = "frame " + std::to_string(f) + " " + track_state_name(out.state) +
                              " confirmation " + std::to_string(out.confirmation);
    if (f < first_covered) {
      CHECK_TEXT(out.state == TrackState::kTracking, where.c_str());
      CHECK_TEXT(e < 0.01, where.c_str());
    } else if (f >= first_clean + 2) {
      // Back on the limb two frames after the cover goes. The fits close the rest of the drift
      // step by step: at 25 fps the prior is a third of the 15 fps one (prior_frame_interval), and
      // each fit stays near the drifted prediction. Host and aarch64 drift and round differently.
      CHECK_TEXT(out.state == TrackState::kTracking, where.c_str());
      CHECK_TEXT(e < 0.08, where.c_str());
      if (e >= 0.01) back_within_1cm = -1;
      else if (back_within_1cm < 0) back_within_1cm = f;
    } else if (f < first_covered + valid_weak_frames) {
      CHECK_TEXT(out.state == TrackState::kDegraded && out.pose_valid, where.c_str());
    } else if (f < first_clean) {
      // Long after the last strong fit: never valid, also not the weak fits after the bank
      // re-initialised on the blank frames.
      CHECK_TEXT(out.state == TrackState::kLost && !out.pose_valid, where.c_str());
    }
  }
  // Within a centimetre a third of a second after the cover goes, and from then on (six frames
  // after it on the host).
  CHECK_TEXT(back_within_1cm >= 0 && back_within_1cm <= first_clean + 8, std::to_string(back_within_1cm).c_str());
}

TEST(TrackerLoop, WeakFitsBeforeTheFirstStrongOneAreNotValidUnlessAskedFor) {
  // The hand covered from the first frame: weak fits from the start, nothing strong behind them.
  const int first_clean = 8, frames = 14;
  SilhouetteSequence seq(frames, screw_pose, 100);
  for (int f = 0; f < first_clean; ++f) cover_hand(seq.rig, seq.person, seq.truth[f], seq.frames[f]);
  for (const bool at_start : {false, true}) {
    TrackerConfig config;
    config.degraded_confirmation = 0.2;  // the covered fits are acceptable, as above
    config.weak_valid_at_start = at_start;
    Tracker tracker;
    Message error;
    CHECK_TRUE(ok(tracker.init(config, seq.rig, seq.person, coarse_start(seq.truth[0]), error)));
    int weak = 0, weak_valid = 0;
    for (int f = 0; f < frames; ++f) {
      TrackOutput out;
      CHECK_TRUE(ok(tracker.step(f, frame_stamp(f), seq.frames[f].views, out)));
      const std::string where = std::string(at_start ? "at start " : "") + "frame " + std::to_string(f) + " " +
                                track_state_name(out.state) + " confirmation " + std::to_string(out.confirmation);
      if (f < first_clean) {
        // Fewer covered frames than max_weak_seconds holds (12 at 25 fps).
        CHECK_TEXT(out.confirmation >= config.degraded_confirmation &&
                       out.confirmation < config.tracking_confirmation, where.c_str());
        ++weak;
        weak_valid += out.pose_valid ? 1 : 0;
        CHECK_TEXT(out.pose_valid == (out.state == TrackState::kDegraded), where.c_str());
      } else if (f >= first_clean + 2) {
        CHECK_TEXT(out.state == TrackState::kTracking && out.pose_valid, where.c_str());
      }
    }
    LONGS_EQUAL(first_clean, weak);
    LONGS_EQUAL(at_start ? first_clean : 0, weak_valid);
  }
}

namespace {
// test_phi() with the forearm turned 30 degrees towards the head and the hand `angle` off the line
// of sight from the rig's centre to the wrist (towards the forearm's side, so the wrist bends
// about 90 - 30 - angle degrees, within the fits' anatomical limit).
Phi hand_towards_the_rig(const Rig& rig, const PersonDimensions& person, double angle) {
  Phi phi = test_phi();
  phi[kAlpha1] = 0.5;
  Vec3 centre = Vec3::Zero();
  for (int c = 0; c < rig.camera_count; ++c) centre += rig.cameras[c].center_world() / rig.camera_count;
  const LimbGeometry<Real> g = limb_geometry<Real>(phi, person);
  const Vec3 towards = (centre - g.p2).normalized();
  const Vec3 across = (g.forearm_axis - g.forearm_axis.dot(towards) * towards).normalized();
  const Vec3 hand = std::cos(angle) * towards + std::sin(angle) * across;
  phi[kAlpha2] = -std::asin(hand.z());
  phi[kBeta2] = std::atan2(hand.y(), hand.x());
  return phi;
}
}  // namespace

TEST(TrackerLoop, AFitWithTheHandSeenEndOnIsNeverValid) {
  // The model's own silhouettes, so the fits sit on them and confirm; only the hand's angle to the
  // cameras' lines of sight differs: 8 degrees from the rig's centre (end-on in all three
  // cameras, which see the wrist from nearly the same direction) or 35 degrees.
  const Rig rig = make_test_rig(3);
  const PersonDimensions person = test_person();
  const int frames = 10;
  for (const double degrees : {8.0, 35.0}) {
    const Phi truth = hand_towards_the_rig(rig, person, degrees * kPi / 180);
    for (const bool rule_on : {true, false}) {
      TrackerConfig config;
      if (!rule_on) config.min_hand_view_angle = 0;
      Tracker tracker;
      Message error;
      CHECK_TRUE(ok(tracker.init(config, rig, person, truth, error)));
      for (int f = 0; f < frames; ++f) {
        SyntheticViews views;
        ViewStyle style;
        style.seed = 300 + static_cast<std::uint32_t>(f);
        render_silhouettes(rig, person, truth, style, views);
        TrackOutput out;
        CHECK_TRUE(ok(tracker.step(f, frame_stamp(f), views.views, out)));
        const std::string where = std::to_string(degrees) + " degrees, rule " + (rule_on ? "on" : "off") +
                                  ", frame " + std::to_string(f) + " " + track_state_name(out.state) +
                                  " confirmation " + std::to_string(out.confirmation);
        CHECK_TEXT(out.confirmation >= config.tracking_confirmation, where.c_str());
        CHECK_TEXT(point_errors(out.phi, truth, person).max() < 0.02, where.c_str());
        const bool end_on = rule_on && degrees < 20;
        CHECK_TEXT(out.pose_valid == !end_on, where.c_str());
        CHECK_TEXT(out.state == (end_on ? TrackState::kLost : TrackState::kTracking), where.c_str());
      }
    }
  }
}
