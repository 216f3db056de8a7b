// A frozen camera through the whole daemon pipeline (src/daemon/pipeline.cpp): the file HAL replays
// the rendered sequence of replay_fixture.hpp with a camera (or every camera) repeating frame 10's
// image for frames 10..21, the tracker runs on the pipeline's tracking thread, and the test reads
// the authenticated stream on 127.0.0.1 as the controller would. A repeated image must be taken
// for a missing camera: never a tracking state on stale images, lost with no valid pose when every
// camera is frozen, tracking again once the images move. Group DaemonCameraScreen: the same for
// the screen's other two checks, one camera of noise and one camera stamped 30 ms late (frames
// 10..15): degraded with a valid pose, that camera out of the mask, counted by the pipeline.
#include <time.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "daemon/pipeline.hpp"
#include "file/file_capture.hpp"
#include "pose_receiver.hpp"
#include "replay_fixture.hpp"

#include <CppUTest/TestHarness.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>


using namespace moccd;
using namespace moccd::daemon;
using namespace moccd::test;

namespace {

constexpr int kFreezeFirst = 10;  // the image of this frame is repeated ...
constexpr int kFreezeLast = 21;   // ... up to this frame: frames 11..21 are repeats
constexpr int kRecovery = 3;      // frames after the freeze within which tracking must resume

StreamKey test_key() {
  StreamKey key;
  for (int i = 0; i < 32; ++i) key.bytes[i] = static_cast<std::uint8_t>(0x51 + i);
  return key;
}

struct FrameSeen {
  int count = 0;  // datagrams with this frame's tracking result
  std::uint8_t state = 2;
  bool pose_valid = false;
  std::uint8_t camera_mask = 0;
};

// The controller's end: the test's receiver (tests/support/pose_receiver.hpp); records each
// frame's result.
struct Controller {
  PoseReceiver receiver{test_key()};
  FrameSeen frames[kReplayFrames];
  std::uint64_t accepted = 0, shutdowns = 0, other_frames = 0;

  Controller() { CHECK(receiver.port() != 0); }

  void drain() {
    receiver.drain([this](const PoseDatagram& pose) {
      ++accepted;
      if (pose.alert == static_cast<std::uint8_t>(StreamAlert::kShutdown)) ++shutdowns;
      if (pose.alert != static_cast<std::uint8_t>(StreamAlert::kNone)) return;
      if (pose.frame_index >= static_cast<std::uint64_t>(kReplayFrames)) {
        ++other_frames;
        return;
      }
      FrameSeen& f = frames[pose.frame_index];
      ++f.count;
      f.state = pose.state;
      f.pose_valid = pose.pose_valid;
      f.camera_mask = pose.camera_mask;
    });
  }
};

void sleep_ms(int ms) {
  timespec t{0, static_cast<long>(ms) * 1000000L};
  nanosleep(&t, nullptr);
}

struct FrozenRun {
  Controller controller;
  PipelineSnapshot snapshot;
};

// Replays the sequence through the daemon's pipeline with the file HAL injecting `fault`.
void run_fault(const hal::FaultEvent& fault, FrozenRun& run) {
  std::unique_ptr<DaemonConfig> config(new DaemonConfig);
  config->hal = HalKind::kFile;
  config->pacing = Pacing::kLockstep;
  config->tracker = replay_config();
  config->stall_timeout_ms = 60000;  // about freezes, not stalls: no alert however slow the machine
  std::snprintf(config->destination, sizeof config->destination, "127.0.0.1:%d", run.controller.receiver.port());
  hal::FileCaptureConfig file;
  file.sequence_dir = replay_dir();
  CHECK_TRUE(file.faults.add(fault));
  hal::FileCapture source(file);
  CHECK_TEXT(ok(source.init_status()), source.last_error().c_str());
  // make_unique: the Pipeline is over-aligned (see tests/daemon/test_daemon_pipeline.cpp).
  std::unique_ptr<Pipeline> pipeline = std::make_unique<Pipeline>();
  Message error;
  CHECK_TEXT(ok(pipeline->init(*config, source, false, source.rig(), source.sequence().person,
                               source.sequence().init, test_key(), 5, error)),
             error.c_str());
  CHECK_TEXT(ok(pipeline->start(error)), error.c_str());
  while (!pipeline->finished()) {
    run.controller.drain();
    sleep_ms(5);
  }
  pipeline->join();
  run.controller.drain();
  run.snapshot = pipeline->snapshot();
}

// A fault of `kind` on `camera` over frames first..last.
hal::FaultEvent fault(hal::FaultKind kind, int camera, int first, int last, std::int64_t value = 0) {
  hal::FaultEvent event;
  event.kind = kind;
  event.camera = camera;
  event.first_frame = first;
  event.last_frame = last;
  event.value = value;
  return event;
}

// Replays the sequence through the daemon's pipeline with `camera` (-1: all) frozen.
void run_frozen(int camera, FrozenRun& run) {
  run_fault(fault(hal::FaultKind::kFreeze, camera, kFreezeFirst, kFreezeLast), run);
}

// What holds for every run: each frame published once, tracking up to frame `good_until` (the
// last good one) and again from kRecovery frames after `fault_last`.
void check_common(const FrozenRun& run, int good_until = kFreezeFirst, int fault_last = kFreezeLast) {
  const Controller& c = run.controller;
  UNSIGNED_LONGLONGS_EQUAL(kReplayFrames, run.snapshot.frames_tracked);
  UNSIGNED_LONGLONGS_EQUAL(0, run.snapshot.frames_dropped);
  UNSIGNED_LONGLONGS_EQUAL(run.snapshot.sequence, c.accepted);
  UNSIGNED_LONGLONGS_EQUAL(1, c.shutdowns);
  UNSIGNED_LONGLONGS_EQUAL(0, c.other_frames);
  UNSIGNED_LONGLONGS_EQUAL(0, c.receiver.verifier().rejected());
  for (int f = 0; f < kReplayFrames; ++f) {
    LONGS_EQUAL_TEXT(1, c.frames[f].count, ("datagrams of frame " + std::to_string(f)).c_str());
    if (c.frames[f].state == static_cast<std::uint8_t>(TrackState::kLost)) CHECK_FALSE(c.frames[f].pose_valid);
  }
  // Frame 10 is still a fresh image; the replay tracks from frame 2 on (test_faults.cpp).
  for (int f = 2; f <= good_until; ++f)
    LONGS_EQUAL_TEXT(0, c.frames[f].state, ("state before the freeze, frame " + std::to_string(f)).c_str());
  // The images move again from frame 22: tracking within kRecovery frames, and it stays.
  for (int f = fault_last + 1 + kRecovery; f < kReplayFrames; ++f)
    LONGS_EQUAL_TEXT(0, c.frames[f].state, ("state after the freeze, frame " + std::to_string(f)).c_str());
}

}  // namespace

// The pipeline's threads allocate and free in other threads than the test's: CppUTest's leak table
// is not thread-safe, so its new/delete bookkeeping is off for this group.
TEST_GROUP(DaemonFrozenCamera) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(DaemonFrozenCamera, OneFrozenCameraIsDegradedNeverTracking) {
  FrozenRun run;
  run_frozen(0, run);
  check_common(run);
  const Controller& c = run.controller;
  // From the first repeated image (frame 11) to the last: degraded on cameras 1 and 2 with a
  // valid pose, camera 0 not among the cameras that delivered.
  for (int f = kFreezeFirst + 1; f <= kFreezeLast; ++f) {
    const std::string where = "frame " + std::to_string(f);
    LONGS_EQUAL_TEXT(static_cast<int>(TrackState::kDegraded), c.frames[f].state, where.c_str());
    CHECK_TEXT(c.frames[f].pose_valid, where.c_str());
    LONGS_EQUAL_TEXT(0, c.frames[f].camera_mask & 1u, where.c_str());
  }
  UNSIGNED_LONGLONGS_EQUAL(kFreezeLast - kFreezeFirst, run.snapshot.frozen_images);
}

TEST(DaemonFrozenCamera, EveryCameraFrozenIsLostWithoutAValidPose) {
  FrozenRun run;
  run_frozen(-1, run);
  check_common(run);
  const Controller& c = run.controller;
  for (int f = kFreezeFirst + 1; f <= kFreezeLast; ++f) {
    const std::string where = "frame " + std::to_string(f);
    LONGS_EQUAL_TEXT(static_cast<int>(TrackState::kLost), c.frames[f].state, where.c_str());
    CHECK_FALSE_TEXT(c.frames[f].pose_valid, where.c_str());
    LONGS_EQUAL_TEXT(0, c.frames[f].camera_mask, where.c_str());
  }
  UNSIGNED_LONGLONGS_EQUAL(3 * (kFreezeLast - kFreezeFirst), run.snapshot.frozen_images);
}

TEST_GROUP(DaemonCameraScreen) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

namespace {

constexpr int kFaultFirst = 10, kFaultLast = 15;

// Camera `camera` is left out of frames kFaultFirst..kFaultLast: degraded, valid, not in the mask.
void check_left_out(const FrozenRun& run, int camera) {
  check_common(run, kFaultFirst - 1, kFaultLast);
  const Controller& c = run.controller;
  for (int f = kFaultFirst; f <= kFaultLast; ++f) {
    const std::string where = "frame " + std::to_string(f);
    LONGS_EQUAL_TEXT(static_cast<int>(TrackState::kDegraded), c.frames[f].state, where.c_str());
    CHECK_TEXT(c.frames[f].pose_valid, where.c_str());
    LONGS_EQUAL_TEXT(0, c.frames[f].camera_mask & (1u << camera), where.c_str());
  }
}

}  // namespace

TEST(DaemonCameraScreen, ACameraOfNoiseIsLeftOut) {
  FrozenRun run;
  run_fault(fault(hal::FaultKind::kNoise, 2, kFaultFirst, kFaultLast), run);
  check_left_out(run, 2);
  UNSIGNED_LONGLONGS_EQUAL(kFaultLast - kFaultFirst + 1, run.snapshot.unstructured_images);
  UNSIGNED_LONGLONGS_EQUAL(0, run.snapshot.skewed_images + run.snapshot.frozen_images);
}

TEST(DaemonCameraScreen, ACameraStampedApartIsLeftOut) {
  // 30 ms, beyond the default 20 ms (half the 25 fps replay's interval).
  FrozenRun run;
  run_fault(fault(hal::FaultKind::kTimestampOffset, 1, kFaultFirst, kFaultLast, 30000000), run);
  check_left_out(run, 1);
  UNSIGNED_LONGLONGS_EQUAL(kFaultLast - kFaultFirst + 1, run.snapshot.skewed_images);
  UNSIGNED_LONGLONGS_EQUAL(0, run.snapshot.unstructured_images + run.snapshot.frozen_images);
}
