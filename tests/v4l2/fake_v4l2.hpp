// A fake V4L2 kernel behind the V4l2System seam: devices that negotiate formats, hand out mmap
// buffers, and produce frames on a simulated clock (frame k of a device at phase + k * period).
// Time advances only inside poll(), so tests are exact and instant. Storage for every buffer is
// allocated when a device is added, so the fake itself never allocates while a test counts heap.
#pragma once

#include <linux/videodev2.h>

#include <cstdint>
#include <string>
#include <vector>

#include "moccd/capacity.hpp"
#include "v4l2/v4l2_system.hpp"

namespace moccd {
namespace test {

struct FakeDeviceSpec {
  std::string path = "/dev/video0";
  bool multiplanar = false;
  std::vector<std::uint32_t> formats = {V4L2_PIX_FMT_GREY};
  int width = 8;
  int height = 4;
  bool fixed_size = false;        // S_FMT keeps width x height whatever is asked
  std::uint32_t row_padding = 0;  // extra bytes per line
  v4l2_fract interval = {1, 30};
  bool rate_settable = true;        // V4L2_CAP_TIMEPERFRAME
  std::vector<v4l2_fract> rates = {{1, 30}, {1, 60}};  // S_PARM picks the nearest of these
  std::uint64_t phase_ns = 0;       // delay of the device's frames after the period grid
  std::uint32_t timestamp_flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
  std::uint64_t timestamp_offset_ns = 0;  // stamp = capture time + offset (EOF devices)
};

class FakeV4l2 final : public hal::V4l2System {
 public:
  int add_device(const FakeDeviceSpec& spec);

  // Raw bytes each produced frame starts with (the rest is zero).
  void set_frame_bytes(int device, const std::vector<std::uint8_t>& bytes);
  // The device skips this frame: its sequence number is used, nothing is delivered.
  void drop_sequence(int device, std::uint32_t sequence);
  void disconnect(int device);  // everything fails with ENODEV, open with ENOENT
  void reconnect(int device);
  void fail_next_dqbuf(int device, int errno_value);
  void flag_next_frame_error(int device);  // the next frame carries V4L2_BUF_FLAG_ERROR
  void stall(int device, bool stalled);    // produces nothing while stalled
  void set_timestamp_flags(int device, std::uint32_t flags);

  // Every ioctl in order: (device, request). Reserved when a device is added; tests read it.
  struct Call {
    int device;
    unsigned long request;
  };
  const std::vector<Call>& calls() const { return calls_; }

  std::uint64_t now() const { return now_; }
  void advance_to(std::uint64_t t) { now_ = t; }
  int open_count(int device) const { return devices_[static_cast<std::size_t>(device)].opens; }
  int mapped_buffers() const;
  bool streaming(int device) const { return devices_[static_cast<std::size_t>(device)].streaming; }
  v4l2_fract interval(int device) const { return devices_[static_cast<std::size_t>(device)].spec.interval; }

  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* argument) override;
  int poll(struct pollfd* fds, nfds_t count, int timeout_ms) override;
  void* mmap(std::size_t length, int fd, std::int64_t offset) override;
  int munmap(void* address, std::size_t length) override;
  std::uint64_t monotonic_ns() override { return now_; }

 private:
  struct Buffer {
    bool queued = false;
    bool done = false;
    bool mapped = false;
    std::uint32_t sequence = 0;
    std::uint64_t stamp_ns = 0;
    std::uint32_t flags = 0;
    std::uint64_t queue_order = 0;
    std::uint64_t done_order = 0;
  };
  struct Device {
    FakeDeviceSpec spec;
    std::vector<std::uint8_t> storage;  // kMaxCaptureBuffers buffers of buffer_size bytes
    std::vector<std::uint8_t> frame_bytes;
    std::vector<std::uint32_t> dropped;
    std::size_t buffer_size = 0;
    int fd = -1;
    int opens = 0;
    bool connected = true;
    bool streaming = false;
    bool stalled = false;
    bool next_error_flag = false;
    int dqbuf_errno = 0;
    std::uint32_t fourcc = 0;
    int width = 0;
    int height = 0;
    int buffer_count = 0;
    Buffer buffers[capacity::kMaxCaptureBuffers];
    std::uint32_t sequence = 0;
    std::uint64_t next_frame_ns = 0;
    std::uint64_t counter = 0;
  };

  Device* by_fd(int fd);
  std::uint32_t buf_type(const Device& d) const;
  std::size_t bytes_per_line(const Device& d) const;
  std::size_t image_bytes(const Device& d) const;
  void fill_format(const Device& d, v4l2_format& f) const;
  int handle_format(Device& d, v4l2_format& f, bool set);
  int handle_parm(Device& d, v4l2_streamparm& p, bool set);
  int handle_buffer(Device& d, unsigned long request, v4l2_buffer& b);
  void produce(Device& d);
  bool next_event(std::uint64_t& when) const;

  std::vector<Device> devices_;
  std::vector<Call> calls_;
  std::uint64_t now_ = 1000000000ull;  // 1 s: keeps end-of-frame subtractions positive
  int next_fd_ = 100;
};

}  // namespace test
}  // namespace moccd
