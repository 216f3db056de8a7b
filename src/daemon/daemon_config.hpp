// The daemon's one configuration file (config/moccd-trackd.example.yaml documents every key). It is
// read and validated once at start; every error names the key. Nothing is parsed afterwards.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/status.hpp"
#include "moccd/tracker.hpp"
#include "moccd/types.hpp"
#include "file/fault_plan.hpp"
#include "moccd/hal/camera_screen.hpp"
#include "libcamera/libcamera_capture.hpp"
#include "v4l2/v4l2_capture.hpp"

namespace moccd {
namespace daemon {

enum class HalKind { kFile, kV4l2, kLibcamera };

// How the file HAL's frames meet a busy tracker.
enum class Pacing {
  kLockstep,      // the capture thread waits for the tracker: every frame is tracked (replays)
  kRecordedRate,  // frames come at the recorded rate; those arriving while the tracker is busy drop
  kFreeRun,       // frames come as fast as files are read; busy-tracker frames drop
};

// Calibration file formats the sensor head's rig may come in (moccd/io/rig_io.hpp).
enum class RigFormat {
  kRigYaml,  // the project's rig.yaml
  kOpenCv,   // one OpenCV FileStorage file per camera; the board of one view is the world
  kKalibr,   // a Kalibr camchain.yaml; camera 0 is the world
};

inline constexpr std::size_t kMaxConfigFileBytes = 64 * 1024;
inline constexpr int kMaxAddressLength = 63;

struct DaemonConfig {
  HalKind hal = HalKind::kFile;

  // hal: file
  char sequence_dir[capacity::kMaxPathLength] = {};
  Pacing pacing = Pacing::kLockstep;
  bool loop = false;
  hal::FaultPlan faults;  // injected camera trouble, for tests of the health paths

  // hal: v4l2 (devices, size, rate; the rest keeps the backend's defaults)
  hal::V4l2CaptureConfig v4l2;

  // hal: libcamera (camera ids, size, rate), where the build has the libcamera backend
  bool have_libcamera = false;
  hal::LibcameraCaptureConfig libcamera;

  // The sensor head's calibration and person; a replay takes them from the sequence instead.
  RigFormat rig_format = RigFormat::kRigYaml;
  char rig_file[capacity::kMaxPathLength] = {};  // rig.yaml or camchain.yaml
  int opencv_file_count = 0;                     // OpenCV: one file per camera, in camera order
  char opencv_files[capacity::kMaxCameras][capacity::kMaxPathLength] = {};
  int opencv_board_view = 0;                     // OpenCV: the view whose board defines the world
  bool have_person = false;
  PersonDimensions person{0, 0};
  bool have_initial_pose = false;
  Phi initial_pose = Phi::Zero();

  TrackerConfig tracker;
  bool parallel_instances = false;  // the MOCCD instances on worker threads

  // output
  char destination[kMaxAddressLength + 1] = "127.0.0.1:47800";
  char key_file[capacity::kMaxPathLength] = {};
  char session_file[capacity::kMaxPathLength] = {};

  // health
  int stall_timeout_ms = 500;    // no tracking result for this long: a lost datagram goes out
  int status_interval_ms = 1000;
  // After a camera_lost alert, the sets in a row the camera must be in again before its next
  // absence is alerted (health_rules.hpp): one second at the head's 30 fps.
  int camera_back_sets = 30;
  // The camera screen before the tracker (hal/camera_screen.hpp): health.min_image_structure is
  // its min_tile_correlation (0: off), health.max_skew_ms its max_skew_ns. Without max_skew_ms
  // (max_skew_ns 0) the screen follows the capture source's pairing tolerance, which the
  // pipeline reads from the source (a streaming backend's once started: the negotiated rate).
  hal::CameraScreenConfig screen;
};

// Reads `path` (at most kMaxConfigFileBytes) over the defaults already in `config`.
Status load_daemon_config(const char* path, DaemonConfig& config, Message& error);

// Whole-config checks, after the command line has had its say. A replay needs no rig, person or
// initial pose in the file (the sequence has them); the sensor head needs all three.
Status validate_daemon_config(const DaemonConfig& config, bool replay, Message& error);

// The tolerance the configured streaming backend will pair within: v4l2/libcamera tolerance_ns,
// or half the frame interval of their fps. 0 where the file does not tell: the file HAL (its
// sequence's rate decides, FileCapture::pairing_tolerance_ns) and a device's own rate.
std::uint64_t configured_pairing_tolerance_ns(const DaemonConfig& config);

// health.max_skew_ms against a pairing tolerance. Refused when tighter: a free-running camera
// that reconnects out of phase is paired anywhere within the pairing tolerance and keeps that
// phase, so a tighter screen would leave it out for good (the pose degraded while the camera
// works). A wider one is allowed. validate_daemon_config checks the configured tolerance, the
// pipeline the source's own once it is known.
Status check_max_skew(const DaemonConfig& config, std::uint64_t pairing_tolerance_ns, Message& error);

const char* hal_kind_name(HalKind kind);

}  // namespace daemon
}  // namespace moccd
