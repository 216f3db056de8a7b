// The V4L2 capture source: up to kMaxCameras grey-scale devices in mmap streaming mode, their
// frames paired into frame sets (frame_pairing.hpp) and converted into the frame pool.
//
// Thread model: none of its own. acquire() drives everything on the caller's thread: it polls all
// open devices, dequeues, pairs, converts into a pool slot and requeues the driver buffers. With
// about 4 buffers per camera the driver keeps capturing while the tracker works on a set; a camera
// whose buffers are all waiting forces the pairing decision, so nothing is held for long. One
// thread, no locks, and the order of events is the order of the calls (which the tests rely on).
//
// Heap: start() allocates the frame pool (FramePool) and nothing else; the driver buffers are
// mmap'd device memory. acquire(), release(), a fault and the reopen of a camera do not allocate.
//
// Faults: a device that disappears (ENODEV), fails (EIO, any other errno), sends timestamps of the
// wrong clock, or stops delivering is reported by one non-ok acquire() (kDeviceLost, kIoError,
// kUnsupported, kTimeout) whose last_error() names the device; call acquire() again to go on. The
// other cameras keep streaming, sets arrive without the faulty camera (present = false), and a
// closed camera is reopened every reopen_interval_ms with the size it had.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/hal/capture.hpp"
#include "moccd/hal/frame_pool.hpp"
#include "v4l2/frame_pairing.hpp"
#include "v4l2/v4l2_camera.hpp"
#include "v4l2/v4l2_system.hpp"

namespace moccd {
namespace hal {

struct V4l2CaptureConfig {
  struct Camera {
    char device[capacity::kMaxPathLength] = {};  // "/dev/video0", from the configuration
    std::uint32_t fourcc = 0;  // V4L2_PIX_FMT_*; 0: the deepest grey format the device offers
    int width = 0;             // 0 and 0: the device's current size
    int height = 0;
  };
  int camera_count = 3;
  Camera cameras[capacity::kMaxCameras];
  // Frame interval in seconds (VIDIOC_S_PARM); a numerator of 0 keeps the devices' rate.
  std::uint32_t interval_numerator = 1;
  std::uint32_t interval_denominator = 30;
  int buffers_per_camera = 4;
  PairingMode pairing = PairingMode::kTimestamp;
  std::uint64_t tolerance_ns = 0;        // 0: half a frame interval
  std::uint64_t partner_timeout_ns = 0;  // 0: two frame intervals
  int min_cameras_per_set = 0;           // 0: 2 for a rig of two or more cameras, else 1
  int camera_timeout_ms = 1000;          // a streaming camera silent this long is reported
  int reopen_interval_ms = 500;          // how often a failed camera is tried again
  // Devices that stamp the end of the frame (V4L2_BUF_FLAG_TSTAMP_SRC_EOF) are moved back by this
  // (exposure plus readout) to estimate the start of exposure; start-of-exposure stamps are kept.
  std::uint64_t eof_to_start_of_exposure_ns = 0;

  void set_device(int camera, const char* path);
};

class V4l2Capture final : public CaptureSource {
 public:
  explicit V4l2Capture(const V4l2CaptureConfig& config,
                       V4l2System& system = posix_v4l2_system());
  ~V4l2Capture() override { stop(); }
  V4l2Capture(const V4l2Capture&) = delete;
  V4l2Capture& operator=(const V4l2Capture&) = delete;

  int camera_count() const override { return config_.camera_count; }
  Status start() override;
  Status acquire(const FrameSet** frames, int timeout_ms) override;
  void release(const FrameSet* frames) override;
  void stop() override;
  const Message& last_error() const override { return error_; }
  CaptureStats stats() const override { return stats_; }

  // What was negotiated, and whether a camera currently streams (for reports and tests).
  const V4l2Camera& camera(int index) const { return cameras_[index]; }
  bool streaming(int index) const { return state_[index] == State::kStreaming; }
  const PairingRules& pairing_rules() const { return rules_; }
  std::uint64_t pairing_tolerance_ns() const override { return rules_.tolerance_ns; }

 private:
  enum class State { kStreaming, kStalled, kFailed };

  V4l2CameraSettings settings(int camera) const;
  Status fault(int camera, std::uint64_t now_ns);
  void reopen_failed(std::uint64_t now_ns);
  Status check_stalls(std::uint64_t now_ns);
  bool deliver(unsigned mask, const FrameSet** frames, Status& status);
  Status discard(unsigned mask);
  std::uint64_t next_wake(std::uint64_t deadline_ns, std::uint64_t pairing_ns) const;
  Status wait_and_dequeue(std::uint64_t wake_ns);

  V4l2CaptureConfig config_;
  V4l2System& system_;
  V4l2Camera cameras_[capacity::kMaxCameras];
  State state_[capacity::kMaxCameras] = {};
  std::uint64_t retry_at_ns_[capacity::kMaxCameras] = {};
  std::uint32_t lost_[capacity::kMaxCameras] = {};  // frames lost since the last delivered one
  int pool_width_[capacity::kMaxCameras] = {};       // a reopened camera must fit its pool images
  int pool_height_[capacity::kMaxCameras] = {};
  Status pending_ = Status::kOk;  // a fault met while a set went out, reported by the next call
  FramePool pool_;
  PairingRules rules_;
  bool started_ = false;
  std::uint64_t frame_index_ = 0;
  Message error_;
  CaptureStats stats_;
};

}  // namespace hal
}  // namespace moccd
