// The libcamera backend's handling of finished requests, without a libcamera type: the backend
// copies each finished request into a RequestOutcome on libcamera's thread (complete()); acquire()
// pairs the cameras' frames into sets (frame_pairing.hpp), converts them into the frame pool and
// hands the requests back through RequestRequeue. LibcameraCapture feeds it from libcamera's
// signals; host tests (tests/libcamera) feed it outcomes libcamera's vimc cannot produce, through
// the same code. Fixed queues, one mutex and one condition variable: no heap.
//
// What each outcome means:
//  - kFrame: a frame, paired and delivered.
//  - kFrameError (FrameMetadata::FrameError): a failed frame; paired like a frame so that the set
//    of that instant goes out without it, counted in frames_dropped and in the camera's next
//    delivered frame's dropped_before, and its request requeued: the camera goes on.
//  - kCancelled (Request::RequestCancelled) outside stop(): libcamera could not queue the request
//    to the device. Reported once by a kIoError naming the camera; that camera is then out of
//    the pairing (the others go on) and its cancelled requests stay here, not requeued.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>

#include "moccd/capacity.hpp"
#include "moccd/hal/capture.hpp"
#include "moccd/hal/frame_pool.hpp"
#include "v4l2/frame_pairing.hpp"
#include "v4l2/pixel_format.hpp"

namespace moccd {
namespace hal {

// What the backend reads of one finished libcamera request.
struct RequestOutcome {
  enum class Kind { kFrame, kFrameError, kCancelled };
  Kind kind = Kind::kFrame;
  int buffer = 0;  // the request's index, which is its buffer's
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_ns = 0;  // SensorTimestamp where the pipeline sets it, else the buffer's
  std::size_t bytes_used = 0;
};

// Hands a finished request back to libcamera (Request::reuse and Camera::queueRequest).
class RequestRequeue {
 public:
  virtual ~RequestRequeue() = default;
  virtual bool requeue(int camera, int buffer) = 0;  // false: libcamera refused it
};

// One camera's stream as start() configured it.
struct RequestCamera {
  const char* id = "";
  const GreyFormat* format = nullptr;
  std::size_t stride = 0;
  int buffer_count = 0;  // its requests, one buffer each, indexed as RequestOutcome::buffer
  const std::uint8_t* buffers[capacity::kMaxCaptureBuffers] = {};  // mapped, read-only
};

class CompletedRequests {
 public:
  // Before libcamera completes any request: the cameras (their ids must outlive this), the
  // pairing, the per-camera timeout, the pool the sets come from and who requeues.
  void reset(int camera_count, const RequestCamera cameras[], const PairingRules& rules,
             int camera_timeout_ms, FramePool& pool, RequestRequeue& requeue);

  // Every camera started and its requests queued: the per-camera timeouts count from now.
  void started();

  // libcamera's thread.
  void complete(int camera, const RequestOutcome& outcome);
  void disconnect(int camera);

  // LibcameraCapture::acquire(): a set, or a fault naming the camera (error, stats.errors).
  Status acquire(const FrameSet** frames, int timeout_ms, Message& error, CaptureStats& stats);

  // Whether libcamera may stop this camera (see LibcameraCapture::stop()): it holds none of the
  // camera's requests, or the device still answers (no node removed, or a request completes
  // within silence_ns). Never for a camera libcamera saw disconnected.
  bool can_stop(int camera, bool node_removed, std::uint64_t silence_ns);

 private:
  struct Waiting {
    RequestOutcome outcome;
    std::uint64_t arrival_ns = 0;
  };
  struct Camera {
    RequestCamera stream;
    // Guarded by mutex_: filled on libcamera's thread, emptied by acquire().
    Waiting queue[capacity::kMaxCaptureBuffers];
    int head = 0;
    int count = 0;
    int cancelled = 0;  // cancelled requests kept here
    bool cancel_reported = false;
    bool disconnected = false;
    std::uint64_t completions = 0;
    // acquire()'s own.
    bool lost = false;
    bool stalled = false;
    bool have_sequence = false;
    std::uint32_t last_sequence = 0;
    std::uint64_t last_frame_ns = 0;
    std::uint32_t lost_frames = 0;
  };

  // Under mutex_: the first fault to report, or kOk.
  Status take_fault(std::uint64_t now_ns, Message& error, CaptureStats& stats);

  Camera cameras_[capacity::kMaxCameras];
  int count_ = 0;
  PairingRules rules_;
  std::uint64_t camera_timeout_ns_ = 0;
  int camera_timeout_ms_ = 0;
  FramePool* pool_ = nullptr;
  RequestRequeue* requeue_ = nullptr;
  std::uint64_t frame_index_ = 0;
  std::mutex mutex_;
  std::condition_variable ready_;
};

}  // namespace hal
}  // namespace moccd
