// A rendered replay for the fault and determinism tests: a moving forearm (a screw-tightening
// motion with reversals) seen by the test rig of synthetic_views.hpp as the model's own
// silhouettes, written once per test process as a sequence folder (rig.yaml, sequence.yaml,
// camN/NNNNNN.pgm), and a driver that replays it through the file HAL (with a FaultPlan) into the
// tracker, as the daemon's pipeline does, recording what the tracker said about every frame.
#pragma once

#include <cstdint>
#include <string>

#include "file/fault_plan.hpp"
#include "moccd/hal/camera_screen.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/rig.hpp"
#include "moccd/track_output.hpp"
#include "moccd/tracker.hpp"
#include "moccd/types.hpp"
#include "silhouette_sequences.hpp"

namespace moccd {
namespace test {

inline constexpr int kReplayFrames = 32;
inline constexpr double kReplayFps = kSequenceFps;

// True pose of every frame of the replay: screw_pose() of silhouette_sequences.hpp.
Phi replay_truth(int frame);

// The coarse initial pose the sequence gives (a few cm and degrees off frame 0's truth):
// coarse_start() of silhouette_sequences.hpp.
Phi replay_init();

// The sequence folder, rendered and written on first use (before any test runs, see the .cpp),
// removed when the process ends.
const std::string& replay_dir();

struct FrameRecord {
  std::uint64_t frame_index = 0;
  std::uint64_t timestamp_ns = 0;
  std::int64_t skew_ns = 0;
  int present = 0;  // cameras the file HAL delivered and the camera screen kept
  TrackState state = TrackState::kLost;
  bool pose_valid = false;
  std::uint8_t camera_mask = 0;
  std::uint8_t cameras_used = 0;
  int frozen = 0;        // cameras whose image repeated their previous one (left out)
  int skewed = 0;        // cameras stamped apart from the others (left out)
  int unstructured = 0;  // cameras whose image had no spatial structure (left out)
  double error = 0;  // largest of the p1, p2, p3 distances to the truth (m)
  Phi phi = Phi::Zero();
};

struct ReplayRun {
  Status start = Status::kOk;
  int frames = 0;
  FrameRecord records[kReplayFrames];
};

// The tracker configuration of the replays: the defaults, or with MOCCD_RELIABILITY_LIGHT set 16
// contour samples per camera and at most 6 iterations (a third of the work; light_tracker() says
// which).
bool light_tracker();
TrackerConfig replay_config();

// The camera screen of the replays: the defaults of hal::CameraScreenConfig (as the daemon's; the
// skew tolerance follows the file HAL's pairing tolerance), with each check switched off by the
// environment to show the tracker without it: MOCCD_RELIABILITY_NO_FREEZE_DETECTOR,
// MOCCD_RELIABILITY_NO_STRUCTURE_CHECK, MOCCD_RELIABILITY_NO_SKEW_CHECK.
hal::CameraScreenConfig replay_screen_config();

// The skew tolerance that screen works with on replay_dir(): half its frame interval (20 ms at
// kReplayFps), unless switched off.
std::uint64_t replay_max_skew_ns();

// Replays replay_dir() with `faults` through FileCapture and the camera screen into a Tracker
// with `config`; the tracker's time is the screened set's.
void run_replay(const hal::FaultPlan& faults, const TrackerConfig& config, ReplayRun& run,
                const hal::CameraScreenConfig& screen_config = replay_screen_config());

}  // namespace test
}  // namespace moccd
