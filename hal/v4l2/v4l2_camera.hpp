// One V4L2 capture device in mmap streaming mode: open and negotiate, map the driver's buffers,
// dequeue frames into a small queue of waiting frames, requeue them once used. The single- and
// multi-planar APIs differ only in where the buffer's plane fields live; `Plane` hides that.
// Nothing here allocates: buffers are the driver's memory, mapped by mmap.
#pragma once

#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/status.hpp"
#include "v4l2/pixel_format.hpp"
#include "v4l2/v4l2_system.hpp"

namespace moccd {
namespace hal {

struct V4l2CameraSettings {
  const char* device = nullptr;
  std::uint32_t fourcc = 0;  // 0: the first supported grey format the device offers
  int width = 0;             // 0 (with height 0): keep the device's current size
  int height = 0;
  std::uint32_t interval_numerator = 1;  // frame interval, seconds; 0 numerator: keep the device's
  std::uint32_t interval_denominator = 30;
  int buffers = 4;
  std::uint64_t eof_to_start_of_exposure_ns = 0;  // subtracted from end-of-frame timestamps
};

// A frame dequeued from the driver and not yet given back.
struct WaitingFrame {
  int buffer = -1;
  std::uint64_t timestamp_ns = 0;  // start of exposure where the driver says so
  std::uint32_t sequence = 0;
  std::uint64_t arrival_ns = 0;
  std::uint32_t dropped_before = 0;  // sequence gap in front of this frame
  std::size_t data_offset = 0;  // where the image starts in the buffer (multi-planar data_offset)
  std::size_t bytes_used = 0;   // image bytes from data_offset on
};

class V4l2Camera {
 public:
  enum class Poll { kNothing, kFrames, kFault };

  V4l2Camera() = default;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;
  ~V4l2Camera() { close(); }

  // Opens, negotiates format, size and rate, maps and queues the buffers. `required_*` (non-zero)
  // must match, so a reopened camera fits the frame pool it had.
  Status open(V4l2System& system, const V4l2CameraSettings& settings, int required_width,
              int required_height, Message& error);
  // VIDIOC_STREAMON. Separate from open() so a rig starts all its free-running sensors together.
  Status start_streaming(Message& error);
  void close();
  bool is_open() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  // Dequeues every finished buffer while the waiting queue has room. kFault: see fault_errno().
  Poll dequeue(Message& error);

  int waiting_count() const { return waiting_count_; }
  bool waiting_full() const { return waiting_count_ >= buffer_count_ - 1; }
  const WaitingFrame& oldest() const { return waiting_[waiting_head_]; }
  const std::uint8_t* oldest_data() const;
  // Gives the oldest waiting frame back to the driver. False with a fault: see fault_errno().
  bool requeue_oldest(Message& error);

  int fault_errno() const { return fault_errno_; }
  void set_fault(int errno_value) { fault_errno_ = errno_value; }
  Status fault_status() const;

  const GreyFormat* format() const { return format_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t bytes_per_line() const { return bytes_per_line_; }
  bool multiplanar() const { return type_ == V4L2_BUF_TYPE_VIDEO_CAPTURE_MPLANE; }
  std::uint64_t frame_interval_ns() const { return frame_interval_ns_; }
  std::uint64_t last_frame_ns() const { return last_frame_ns_; }
  // The latest frame's timestamp was taken at the end of the frame (V4L2_BUF_FLAG_TSTAMP_SRC_EOF).
  bool end_of_frame_stamps() const { return end_of_frame_; }

 private:
  Status negotiate(const V4l2CameraSettings& settings, int required_width, int required_height,
                   Message& error);
  Status set_rate(const V4l2CameraSettings& settings, Message& error);
  Status map_buffers(int count, Message& error);
  bool queue(int index);
  void prepare(v4l2_buffer& buffer, v4l2_plane& plane, int index) const;
  Status fail(Status status, Message& error, const char* what);

  V4l2System* system_ = nullptr;
  const char* device_ = "";
  int fd_ = -1;
  std::uint32_t type_ = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  bool streaming_ = false;
  const GreyFormat* format_ = nullptr;
  int width_ = 0;
  int height_ = 0;
  std::size_t bytes_per_line_ = 0;
  std::uint64_t frame_interval_ns_ = 0;
  std::uint64_t eof_offset_ns_ = 0;

  struct Mapping {
    void* address = nullptr;
    std::size_t length = 0;
  };
  Mapping buffers_[capacity::kMaxCaptureBuffers];
  int buffer_count_ = 0;

  WaitingFrame waiting_[capacity::kMaxCaptureBuffers];
  int waiting_head_ = 0;
  int waiting_count_ = 0;

  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t last_frame_ns_ = 0;
  bool end_of_frame_ = false;
  std::uint32_t error_drops_ = 0;  // buffers the driver flagged as corrupt since the last frame
  int fault_errno_ = 0;
  bool fault_unsupported_ = false;
};

}  // namespace hal
}  // namespace moccd
