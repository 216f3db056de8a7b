// Camera faults injected by the file HAL (hal/file/fault_plan.hpp) into a rendered replay of the
// model's own silhouettes, which the tracker follows to about a centimetre, so that these tests are
// about the handling of faults and not about accuracy. For every fault: no crash, the state leaves
// tracking within a bounded number of frames (where the images are bad), tracking resumes when the
// input recovers, and no pose is reported valid that is off. Each test records its measured outcome
// for the table in docs/reliability.md (fault_table.hpp).
#include <cfenv>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "fault_table.hpp"
#include "replay_fixture.hpp"

#include <CppUTest/TestHarness.h>


using namespace moccd;
using namespace moccd::test;

namespace {

// A pose off by more than this is wrong: five times what this scene gives while tracking, and well
// inside the 12 cm of the safety figure (issue 11). The light tracker (MOCCD_RELIABILITY_LIGHT) is
// held to the safety figure itself: with a third of the samples it is less accurate under striped
// images (docs/reliability.md, findings).
double wrong_pose() { return light_tracker() ? 0.12 : 0.05; }
constexpr int kFirst = 10;  // the fault window of most cases: frames 10..15
constexpr int kLast = 15;

enum class Expect {
  kTrackOn,        // the images are good: the pose stays valid through the fault
  kDegrade,        // a camera is gone: degraded, the pose stays valid on the others
  kLose,           // nothing usable: lost, no valid pose
  kDegradeOrLose,  // leaves tracking; a valid pose, if any, must be right
  kDegradeWhereMissing,  // frames that lack a camera are degraded with a valid pose
};

const char* expect_text(Expect e) {
  switch (e) {
    case Expect::kTrackOn: return "tracking goes on";
    case Expect::kDegrade: return "degraded, pose valid";
    case Expect::kLose: return "lost, no valid pose";
    case Expect::kDegradeOrLose: return "degraded or lost";
    case Expect::kDegradeWhereMissing: return "degraded where a frame is missing";
  }
  return "";
}

struct FaultCase {
  int order;
  const char* name;
  const char* fault;
  hal::FaultKind kind;
  int camera;        // -1: every camera
  int first, last;   // last -1: to the end of the replay
  std::int64_t value = 0;
  double probability = 1.0;
  Expect expect = Expect::kLose;
  int max_reaction = 1;  // frames from the fault's start until the state leaves tracking
  int max_recovery = 3;  // frames from the fault's end until tracking again
};

bool verbose() { return std::getenv("MOCCD_RELIABILITY_VERBOSE") != nullptr; }

void run_case(const FaultCase& c) {
  hal::FaultPlan plan;
  hal::FaultEvent event;
  event.kind = c.kind;
  event.camera = c.camera;
  event.first_frame = c.first;
  event.last_frame = c.last;
  event.value = c.value;
  event.probability = c.probability;
  CHECK_TRUE(plan.add(event));
  static ReplayRun run;  // 32 records with their poses: kept off the stack
  run_replay(plan, replay_config(), run);
  CHECK_TEXT(ok(run.start), status_name(run.start));
  LONGS_EQUAL(kReplayFrames, run.frames);

  const int last = c.last < 0 ? kReplayFrames - 1 : c.last;
  FaultOutcome o;
  o.order = c.order;
  o.name = c.name;
  o.fault = c.fault;
  o.expected = expect_text(c.expect);
  o.window_first = c.first;
  o.window_last = c.last;
  o.window_frames = last - c.first + 1;
  for (int f = 0; f < run.frames; ++f) {
    const FrameRecord& r = run.records[f];
    if (verbose()) {
      std::fprintf(stderr,
                   "%s frame %2d: kept %d frozen %d skewed %d unstructured %d state %-8s valid %d mask %u "
                   "used %u error %6.1f mm skew %lld us\n",
                   c.name, f, r.present, r.frozen, r.skewed, r.unstructured, track_state_name(r.state), r.pose_valid ? 1 : 0,
                   r.camera_mask, r.cameras_used, r.error * 1000, static_cast<long long>(r.skew_ns / 1000));
    }
    LONGS_EQUAL(f, static_cast<long>(r.frame_index));
    // Before the fault the track is established: the fault hits a tracker that is tracking.
    if (f >= 2 && f < c.first) CHECK_TEXT(r.state == TrackState::kTracking, c.name);
    // Whatever the fault: lost never carries a valid pose, tracking needs every camera.
    if (r.state == TrackState::kLost) CHECK_FALSE(r.pose_valid);
    if (r.state == TrackState::kTracking) LONGS_EQUAL(3, r.present);
    if (r.pose_valid) {
      if (r.error > o.max_valid_error) o.max_valid_error = r.error;
      if (r.error > wrong_pose()) ++o.wrong_valid;
    }
    const bool in_window = f >= c.first && f <= last;
    // The camera screen leaves nothing out of a good frame set.
    if (!in_window) {
      LONGS_EQUAL_TEXT(0, r.skewed, "a camera of a good set left out as skewed");
      LONGS_EQUAL_TEXT(0, r.unstructured, "a camera of a good set left out as without structure");
    }
    // A camera stamped apart from the others: the set reports the skew, and the camera screen
    // leaves that camera out where the skew is beyond its tolerance.
    if (c.kind == hal::FaultKind::kTimestampOffset && c.camera >= 0) {
      LONGS_EQUAL(in_window ? std::llabs(c.value) : 0, std::llabs(r.skew_ns));
      const bool beyond = static_cast<std::uint64_t>(std::llabs(c.value)) > replay_max_skew_ns();
      LONGS_EQUAL(in_window && beyond ? 1 : 0, r.skewed);
    }
    // A camera of noise: the screen finds no structure in it and leaves it out.
    if (c.kind == hal::FaultKind::kNoise && in_window && replay_screen_config().min_tile_correlation > 0) {
      LONGS_EQUAL(c.camera < 0 ? 3 : 1, r.unstructured);
    }
    if (in_window) {
      if (o.reaction < 0 && r.state != TrackState::kTracking) o.reaction = f - c.first;
      if (r.pose_valid) ++o.valid_in_window;
    }
    if (c.last >= 0 && f > c.last && o.recovery < 0 && r.state == TrackState::kTracking) {
      o.recovery = f - (c.last + 1);
    }
  }
  record_outcome(o);

  LONGS_EQUAL_TEXT(0, o.wrong_valid, "poses reported valid that are off (5 cm; light tracker 12 cm)");
  switch (c.expect) {
    case Expect::kTrackOn:
      LONGS_EQUAL_TEXT(o.window_frames, o.valid_in_window, "a valid pose in every frame of the fault");
      break;
    case Expect::kDegradeWhereMissing: {
      int missing = 0;
      for (int f = c.first; f <= last; ++f) {
        const FrameRecord& r = run.records[f];
        if (r.present == 3) continue;
        ++missing;
        CHECK_TEXT(r.state == TrackState::kDegraded && r.pose_valid, "degraded and valid without the camera");
      }
      CHECK_TEXT(missing > 0, "the fault hit some frames");
      break;
    }
    case Expect::kDegrade:
    case Expect::kLose:
    case Expect::kDegradeOrLose: {
      CHECK_TEXT(o.reaction >= 0 && o.reaction <= c.max_reaction, "left tracking in time");
      for (int f = c.first + o.reaction; f <= last; ++f) {
        const FrameRecord& r = run.records[f];
        CHECK_TEXT(r.state != TrackState::kTracking, "stays out of tracking while the fault lasts");
        if (c.expect == Expect::kLose) CHECK_TEXT(!r.pose_valid, "no valid pose while nothing is seen");
        if (c.expect == Expect::kDegrade) CHECK_TEXT(r.pose_valid, "the pose stays valid on the other cameras");
      }
      break;
    }
  }
  if (c.last >= 0) {
    CHECK_TEXT(o.recovery >= 0 && o.recovery <= c.max_recovery, "tracking resumes when the input recovers");
  } else {
    LONGS_EQUAL_TEXT(-1, o.recovery, "no recovery while the fault lasts");
    for (int f = c.first + (o.reaction < 0 ? 0 : o.reaction); f < kReplayFrames; ++f)
      CHECK_TEXT(run.records[f].state != TrackState::kTracking, "never tracking again");
  }
}

}  // namespace

// Three groups, so that CTest runs them in parallel (each is one process).
TEST_GROUP(FaultsCameraLoss) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};
TEST_GROUP(FaultsCorruptImages) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};
TEST_GROUP(FaultsTimingAndFreeze) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

using hal::FaultKind;

TEST(FaultsCameraLoss, DroppedFramesOfEveryCamera) {
  run_case({0, "drop_all", "every camera's frames dropped", FaultKind::kDrop, -1, kFirst, kLast, 0, 1.0,
            Expect::kLose, 0, 3});
}

TEST(FaultsCameraLoss, HalfTheFramesOfOneCameraDropped) {
  run_case({1, "drop_one_half", "camera 0 drops half its frames", FaultKind::kDrop, 0, kFirst, kLast, 0, 0.5,
            Expect::kDegradeWhereMissing, 0, 0});
}

TEST(FaultsCameraLoss, OneCameraMissingForAWhile) {
  run_case({2, "missing_one", "camera 1 missing", FaultKind::kMissing, 1, kFirst, kLast, 0, 1.0,
            Expect::kDegrade, 0, 2});
}

TEST(FaultsCameraLoss, OneCameraNeverReturns) {
  run_case({3, "missing_one_forever", "camera 2 gone for good", FaultKind::kMissing, 2, kFirst, -1, 0, 1.0,
            Expect::kDegrade, 0, 0});
}

TEST(FaultsCameraLoss, EveryCameraNeverReturns) {
  run_case({4, "missing_all_forever", "every camera gone for good", FaultKind::kMissing, -1, kFirst, -1, 0,
            1.0, Expect::kLose, 0, 0});
}

TEST(FaultsCorruptImages, AllBlack) {
  run_case({5, "black_all", "every image all black", FaultKind::kBlack, -1, kFirst, kLast, 0, 1.0,
            Expect::kLose, 0, 3});
}

TEST(FaultsCorruptImages, OneCameraBlack) {
  run_case({6, "black_one", "camera 0 all black", FaultKind::kBlack, 0, kFirst, kLast, 0, 1.0,
            Expect::kDegradeOrLose, 1, 3});
}

TEST(FaultsCorruptImages, AllSaturated) {
  run_case({7, "saturated_all", "every image saturated", FaultKind::kSaturated, -1, kFirst, kLast, 0, 1.0,
            Expect::kLose, 0, 3});
}

TEST(FaultsCorruptImages, OneCameraSaturated) {
  run_case({8, "saturated_one", "camera 1 saturated", FaultKind::kSaturated, 1, kFirst, kLast, 0, 1.0,
            Expect::kDegradeOrLose, 1, 3});
}

TEST(FaultsCorruptImages, AllNoise) {
  run_case({9, "noise_all", "every image uniform noise", FaultKind::kNoise, -1, kFirst, kLast, 0, 1.0,
            Expect::kLose, 0, 3});
}

TEST(FaultsCorruptImages, OneCameraNoise) {
  run_case({10, "noise_one", "camera 2 uniform noise", FaultKind::kNoise, 2, kFirst, kLast, 0, 1.0,
            Expect::kDegrade, 0, 3});
}

TEST(FaultsCorruptImages, AllStripes) {
  run_case({11, "stripes_all", "every image striped (readout fault)", FaultKind::kStripes, -1, kFirst, kLast,
            0, 1.0, Expect::kDegradeOrLose, 1, 3});
}

TEST(FaultsTimingAndFreeze, TimestampsOutOfOrder) {
  run_case({12, "timestamps_backwards", "every timestamp 200 ms early", FaultKind::kTimestampOffset, -1,
            kFirst, kFirst + 2, -200000000, 1.0, Expect::kTrackOn, 0, 0});
}

TEST(FaultsTimingAndFreeze, TimestampSkewBeyondPairingTolerance) {
  run_case({13, "timestamp_skew", "camera 1 stamped 30 ms late", FaultKind::kTimestampOffset, 1, kFirst,
            kLast, 30000000, 1.0, Expect::kDegrade, 0, 3});
}

TEST(FaultsTimingAndFreeze, OneCameraFrozen) {
  run_case({14, "freeze_one", "camera 0 repeats frame 10", FaultKind::kFreeze, 0, kFirst, kFirst + 11, 0,
            1.0, Expect::kDegrade, 1, 3});
}

TEST(FaultsTimingAndFreeze, EveryCameraFrozen) {
  run_case({15, "freeze_all", "every camera repeats frame 10", FaultKind::kFreeze, -1, kFirst, kFirst + 11,
            0, 1.0, Expect::kLose, 1, 3});
}
