// The libcamera capture source: up to kMaxCameras cameras of a libcamera CameraManager, one raw
// or grey stream each, paired into frame sets by SensorTimestamp (frame_pairing.hpp) and
// converted into the frame pool.
//
// Thread model: libcamera runs its own threads; requests complete on the camera manager's thread,
// which only copies what the backend reads of the finished request (a RequestOutcome) into a fixed
// per-camera queue of CompletedRequests (completed_requests.hpp: a mutex and a condition variable,
// no allocation on our side). acquire() waits on that queue on the caller's thread, pairs,
// converts into a pool slot and requeues the request (Request::reuse, created once in start()).
// CompletedRequests holds no libcamera type, so host tests drive it with outcomes vimc cannot give.
//
// Heap: start() allocates: the CameraManager, the configurations, the FrameBufferAllocator's
// buffers, the requests and the frame pool. After start() this class allocates nothing, but
// libcamera does, inside calls this class cannot avoid: Camera::queueRequest() and the request
// completion (its signals, control lists, the IPA's messages and the V4L2 buffer bookkeeping of the
// pipeline handler). The no-heap contract therefore holds for the tracker core and the V4L2
// backend, not for this backend's steady state.
//
// Faults: a camera that disappears (Camera::disconnected), a request libcamera cancelled (it could
// not queue it to the device), a refused requeue and a camera silent for camera_timeout_ms are
// reported by one non-ok acquire() naming the camera id; the others go on. A failed frame
// (FrameMetadata::FrameError) is a drop, as a corrupt V4L2 buffer is. A lost camera is not
// reopened here: stop() and start() again. A camera removed while it
// streamed cannot be stopped or destroyed by libcamera 0.0.3 (it would abort the process): stop()
// keeps its objects until the process exits, says so in last_error(), and start() then refuses.
#pragma once

#include <cstdint>
#include <memory>

#include "moccd/capacity.hpp"
#include "moccd/hal/capture.hpp"
#include "moccd/hal/frame_pool.hpp"
#include "v4l2/frame_pairing.hpp"

namespace moccd {
namespace hal {

struct LibcameraCaptureConfig {
  int camera_count = 1;
  // libcamera camera ids; an empty id takes the manager's next camera in its own order.
  char camera_ids[capacity::kMaxCameras][capacity::kMaxPathLength] = {};
  int width = 0;  // 0 and 0: the pipeline's default size for a raw stream
  int height = 0;
  // Frame interval through controls::FrameDurationLimits, where the camera has that control.
  std::uint32_t interval_numerator = 1;
  std::uint32_t interval_denominator = 30;
  int buffers_per_camera = 4;
  PairingMode pairing = PairingMode::kTimestamp;
  std::uint64_t tolerance_ns = 0;        // 0: half a frame interval
  std::uint64_t partner_timeout_ns = 0;  // 0: two frame intervals
  int min_cameras_per_set = 0;           // 0: 2 for a rig of two or more cameras, else 1
  int camera_timeout_ms = 1000;
};

class LibcameraCapture final : public CaptureSource {
 public:
  explicit LibcameraCapture(const LibcameraCaptureConfig& config);
  ~LibcameraCapture() override;
  LibcameraCapture(const LibcameraCapture&) = delete;
  LibcameraCapture& operator=(const LibcameraCapture&) = delete;

  int camera_count() const override { return config_.camera_count; }
  Status start() override;
  Status acquire(const FrameSet** frames, int timeout_ms) override;
  void release(const FrameSet* frames) override;
  void stop() override;
  const Message& last_error() const override { return error_; }
  CaptureStats stats() const override { return stats_; }

  // What start() chose, for reports: "SGRBG8 640x480 (raw as grey)".
  const char* stream_description(int camera) const;
  const char* camera_id(int camera) const;
  bool frame_rate_set(int camera) const;
  const PairingRules& pairing_rules() const { return rules_; }
  std::uint64_t pairing_tolerance_ns() const override { return rules_.tolerance_ns; }

  struct Engine;  // libcamera objects and the completion queues (libcamera_capture.cpp)

 private:
  LibcameraCaptureConfig config_;
  std::unique_ptr<Engine> engine_;
  FramePool pool_;
  PairingRules rules_;
  Message error_;
  CaptureStats stats_;
};

}  // namespace hal
}  // namespace moccd
