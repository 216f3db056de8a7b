#include "fake_v4l2.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace moccd {
namespace test {
namespace {

constexpr std::int64_t kMapStride = 1 << 20;  // mmap offset of buffer i: i * kMapStride

std::uint64_t period_of(const v4l2_fract& f) {
  return static_cast<std::uint64_t>(f.numerator) * 1000000000ull / f.denominator;
}

}  // namespace

int FakeV4l2::add_device(const FakeDeviceSpec& spec) {
  Device d;
  d.spec = spec;
  d.fourcc = spec.formats.empty() ? 0 : spec.formats.front();
  d.width = spec.width;
  d.height = spec.height;
  // Big enough for any size the tests ask, in 16-bit samples plus padding.
  d.buffer_size = static_cast<std::size_t>(64 * 64 * 2 + 64 * spec.row_padding) +
                  static_cast<std::size_t>(spec.width * spec.height * 2) +
                  static_cast<std::size_t>(spec.height) * spec.row_padding;
  d.storage.assign(d.buffer_size * capacity::kMaxCaptureBuffers, 0);
  d.frame_bytes.reserve(d.buffer_size);
  devices_.push_back(std::move(d));
  calls_.reserve(4096);
  return static_cast<int>(devices_.size()) - 1;
}

void FakeV4l2::set_frame_bytes(int device, const std::vector<std::uint8_t>& bytes) {
  devices_[static_cast<std::size_t>(device)].frame_bytes = bytes;
}
void FakeV4l2::drop_sequence(int device, std::uint32_t sequence) {
  devices_[static_cast<std::size_t>(device)].dropped.push_back(sequence);
}
void FakeV4l2::disconnect(int device) { devices_[static_cast<std::size_t>(device)].connected = false; }
void FakeV4l2::reconnect(int device) {
  Device& d = devices_[static_cast<std::size_t>(device)];
  d.connected = true;
  d.streaming = false;
  d.fd = -1;
}
void FakeV4l2::fail_next_dqbuf(int device, int errno_value) {
  devices_[static_cast<std::size_t>(device)].dqbuf_errno = errno_value;
}
void FakeV4l2::flag_next_frame_error(int device) {
  devices_[static_cast<std::size_t>(device)].next_error_flag = true;
}
void FakeV4l2::stall(int device, bool stalled) {
  devices_[static_cast<std::size_t>(device)].stalled = stalled;
}
void FakeV4l2::set_timestamp_flags(int device, std::uint32_t flags) {
  devices_[static_cast<std::size_t>(device)].spec.timestamp_flags = flags;
}

int FakeV4l2::mapped_buffers() const {
  int n = 0;
  for (const Device& d : devices_) {
    for (const Buffer& b : d.buffers) n += b.mapped ? 1 : 0;
  }
  return n;
}

FakeV4l2::Device* FakeV4l2::by_fd(int fd) {
  for (Device& d : devices_) {
    if (d.fd == fd && fd >= 0) return &d;
  }
  return nullptr;
}

int FakeV4l2::open(const char* path, int /*flags*/) {
  for (Device& d : devices_) {
    if (d.spec.path != path) continue;
    if (!d.connected) break;
    if (d.fd >= 0) {
      errno = EBUSY;
      return -1;
    }
    d.fd = next_fd_++;
    ++d.opens;
    return d.fd;
  }
  errno = ENOENT;
  return -1;
}

int FakeV4l2::close(int fd) {
  Device* d = by_fd(fd);
  if (d == nullptr) {
    errno = EBADF;
    return -1;
  }
  d->fd = -1;
  d->streaming = false;
  d->buffer_count = 0;
  for (Buffer& b : d->buffers) b = Buffer{};
  return 0;
}

std::uint32_t FakeV4l2::buf_type(const Device& d) const {
  return d.spec.multiplanar ? V4L2_BUF_TYPE_VIDEO_CAPTURE_MPLANE : V4L2_BUF_TYPE_VIDEO_CAPTURE;
}

std::size_t FakeV4l2::bytes_per_line(const Device& d) const {
  std::size_t row = static_cast<std::size_t>(d.width);
  if (d.fourcc == V4L2_PIX_FMT_Y10P) {
    row = (row + 3) / 4 * 5;
  } else if (d.fourcc != V4L2_PIX_FMT_GREY) {
    row *= 2;
  }
  return row + d.spec.row_padding;
}

std::size_t FakeV4l2::image_bytes(const Device& d) const {
  return bytes_per_line(d) * static_cast<std::size_t>(d.height);
}

void FakeV4l2::fill_format(const Device& d, v4l2_format& f) const {
  const std::uint32_t type = f.type;
  f = v4l2_format{};
  f.type = type;
  if (d.spec.multiplanar) {
    f.fmt.pix_mp.width = static_cast<std::uint32_t>(d.width);
    f.fmt.pix_mp.height = static_cast<std::uint32_t>(d.height);
    f.fmt.pix_mp.pixelformat = d.fourcc;
    f.fmt.pix_mp.num_planes = 1;
    f.fmt.pix_mp.plane_fmt[0].bytesperline = static_cast<std::uint32_t>(bytes_per_line(d));
    f.fmt.pix_mp.plane_fmt[0].sizeimage = static_cast<std::uint32_t>(image_bytes(d));
  } else {
    f.fmt.pix.width = static_cast<std::uint32_t>(d.width);
    f.fmt.pix.height = static_cast<std::uint32_t>(d.height);
    f.fmt.pix.pixelformat = d.fourcc;
    f.fmt.pix.bytesperline = static_cast<std::uint32_t>(bytes_per_line(d));
    f.fmt.pix.sizeimage = static_cast<std::uint32_t>(image_bytes(d));
  }
}

int FakeV4l2::handle_format(Device& d, v4l2_format& f, bool set) {
  if (f.type != buf_type(d)) {
    errno = EINVAL;
    return -1;
  }
  if (set) {
    if (d.streaming || d.buffer_count > 0) {
      errno = EBUSY;
      return -1;
    }
    const std::uint32_t asked = d.spec.multiplanar ? f.fmt.pix_mp.pixelformat : f.fmt.pix.pixelformat;
    // Like a driver: an unknown format becomes the first it has.
    const bool known = std::find(d.spec.formats.begin(), d.spec.formats.end(), asked) !=
                       d.spec.formats.end();
    d.fourcc = known ? asked : d.spec.formats.front();
    if (!d.spec.fixed_size) {
      d.width = static_cast<int>(d.spec.multiplanar ? f.fmt.pix_mp.width : f.fmt.pix.width);
      d.height = static_cast<int>(d.spec.multiplanar ? f.fmt.pix_mp.height : f.fmt.pix.height);
      d.width = std::min(std::max(d.width, 1), 64);
      d.height = std::min(std::max(d.height, 1), 64);
    }
  }
  fill_format(d, f);
  return 0;
}

int FakeV4l2::handle_parm(Device& d, v4l2_streamparm& p, bool set) {
  if (p.type != buf_type(d)) {
    errno = EINVAL;
    return -1;
  }
  if (set && d.spec.rate_settable) {
    const std::uint64_t asked = period_of(p.parm.capture.timeperframe);
    v4l2_fract best = d.spec.interval;
    std::uint64_t best_diff = ~0ull;
    for (const v4l2_fract& r : d.spec.rates) {
      const std::uint64_t period = period_of(r);
      const std::uint64_t diff = period > asked ? period - asked : asked - period;
      if (diff < best_diff) {
        best_diff = diff;
        best = r;
      }
    }
    d.spec.interval = best;
  }
  p = v4l2_streamparm{};
  p.type = buf_type(d);
  p.parm.capture.capability = d.spec.rate_settable ? V4L2_CAP_TIMEPERFRAME : 0;
  p.parm.capture.timeperframe = d.spec.interval;
  return 0;
}

int FakeV4l2::handle_buffer(Device& d, unsigned long request, v4l2_buffer& b) {
  if (b.type != buf_type(d) || b.memory != V4L2_MEMORY_MMAP ||
      (d.spec.multiplanar && (b.m.planes == nullptr || b.length < 1))) {
    errno = EINVAL;
    return -1;
  }
  if (request == VIDIOC_DQBUF) {
    if (d.dqbuf_errno != 0) {
      errno = d.dqbuf_errno;
      d.dqbuf_errno = 0;
      return -1;
    }
    int oldest = -1;
    for (int i = 0; i < d.buffer_count; ++i) {
      if (d.buffers[i].done && (oldest < 0 || d.buffers[i].done_order < d.buffers[oldest].done_order)) {
        oldest = i;
      }
    }
    if (oldest < 0) {
      errno = EAGAIN;
      return -1;
    }
    Buffer& buf = d.buffers[oldest];
    buf.done = false;
    b.index = static_cast<std::uint32_t>(oldest);
    b.sequence = buf.sequence;
    b.flags = buf.flags;
    b.field = V4L2_FIELD_NONE;
    b.timestamp.tv_sec = static_cast<time_t>(buf.stamp_ns / 1000000000ull);
    b.timestamp.tv_usec = static_cast<suseconds_t>((buf.stamp_ns % 1000000000ull) / 1000ull);
    if (d.spec.multiplanar) {
      b.m.planes[0].bytesused = static_cast<std::uint32_t>(image_bytes(d));
      b.m.planes[0].length = static_cast<std::uint32_t>(d.buffer_size);
      b.m.planes[0].m.mem_offset = static_cast<std::uint32_t>(oldest * kMapStride);
      b.m.planes[0].data_offset = 0;
    } else {
      b.bytesused = static_cast<std::uint32_t>(image_bytes(d));
    }
    return 0;
  }
  if (b.index >= static_cast<std::uint32_t>(d.buffer_count)) {
    errno = EINVAL;
    return -1;
  }
  Buffer& buf = d.buffers[b.index];
  if (request == VIDIOC_QUERYBUF) {
    if (d.spec.multiplanar) {
      b.m.planes[0].length = static_cast<std::uint32_t>(d.buffer_size);
      b.m.planes[0].m.mem_offset = static_cast<std::uint32_t>(b.index * kMapStride);
      b.length = 1;
    } else {
      b.length = static_cast<std::uint32_t>(d.buffer_size);
      b.m.offset = static_cast<std::uint32_t>(b.index * kMapStride);
    }
    return 0;
  }
  // VIDIOC_QBUF
  if (buf.queued || buf.done) {
    errno = EINVAL;
    return -1;
  }
  buf.queued = true;
  buf.queue_order = d.counter++;
  return 0;
}

int FakeV4l2::ioctl(int fd, unsigned long request, void* argument) {
  Device* found = by_fd(fd);
  if (found == nullptr) {
    errno = EBADF;
    return -1;
  }
  Device& d = *found;
  if (calls_.size() < calls_.capacity()) {
    calls_.push_back(Call{static_cast<int>(found - devices_.data()), request});
  }
  if (!d.connected) {
    errno = ENODEV;
    return -1;
  }
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto* cap = static_cast<v4l2_capability*>(argument);
      *cap = v4l2_capability{};
      std::snprintf(reinterpret_cast<char*>(cap->driver), sizeof cap->driver, "fake");
      cap->device_caps = V4L2_CAP_STREAMING | (d.spec.multiplanar ? V4L2_CAP_VIDEO_CAPTURE_MPLANE
                                                                 : V4L2_CAP_VIDEO_CAPTURE);
      cap->capabilities = cap->device_caps | V4L2_CAP_DEVICE_CAPS;
      return 0;
    }
    case VIDIOC_ENUM_FMT: {
      auto* desc = static_cast<v4l2_fmtdesc*>(argument);
      if (desc->type != buf_type(d) || desc->index >= d.spec.formats.size()) {
        errno = EINVAL;
        return -1;
      }
      desc->pixelformat = d.spec.formats[desc->index];
      return 0;
    }
    case VIDIOC_G_FMT:
      return handle_format(d, *static_cast<v4l2_format*>(argument), false);
    case VIDIOC_S_FMT:
      return handle_format(d, *static_cast<v4l2_format*>(argument), true);
    case VIDIOC_G_PARM:
      return handle_parm(d, *static_cast<v4l2_streamparm*>(argument), false);
    case VIDIOC_S_PARM:
      return handle_parm(d, *static_cast<v4l2_streamparm*>(argument), true);
    case VIDIOC_REQBUFS: {
      auto* req = static_cast<v4l2_requestbuffers*>(argument);
      if (req->type != buf_type(d) || req->memory != V4L2_MEMORY_MMAP) {
        errno = EINVAL;
        return -1;
      }
      if (req->count > 0 && image_bytes(d) > d.buffer_size) {
        errno = ENOMEM;
        return -1;
      }
      const int count = std::min<int>(static_cast<int>(req->count), capacity::kMaxCaptureBuffers);
      d.buffer_count = count;
      for (Buffer& b : d.buffers) b = Buffer{};
      req->count = static_cast<std::uint32_t>(count);
      return 0;
    }
    case VIDIOC_QUERYBUF:
    case VIDIOC_QBUF:
    case VIDIOC_DQBUF:
      return handle_buffer(d, request, *static_cast<v4l2_buffer*>(argument));
    case VIDIOC_STREAMON:
      d.streaming = true;
      d.sequence = 0;
      // The first frame one period (plus the device's phase) after streaming starts.
      d.next_frame_ns = now_ + period_of(d.spec.interval) + d.spec.phase_ns;
      return 0;
    case VIDIOC_STREAMOFF:
      d.streaming = false;
      for (Buffer& b : d.buffers) {
        b.queued = false;
        b.done = false;
      }
      return 0;
    default:
      errno = ENOTTY;
      return -1;
  }
}

void FakeV4l2::produce(Device& d) {
  const std::uint64_t taken = d.next_frame_ns;
  d.next_frame_ns += period_of(d.spec.interval);
  const std::uint32_t sequence = d.sequence++;
  if (std::find(d.dropped.begin(), d.dropped.end(), sequence) != d.dropped.end()) return;
  int first = -1;
  for (int i = 0; i < d.buffer_count; ++i) {
    if (d.buffers[i].queued && (first < 0 || d.buffers[i].queue_order < d.buffers[first].queue_order)) {
      first = i;
    }
  }
  if (first < 0) return;  // no buffer queued: the driver drops the frame, the sequence moves on
  Buffer& b = d.buffers[first];
  b.queued = false;
  b.done = true;
  b.sequence = sequence;
  b.stamp_ns = taken + d.spec.timestamp_offset_ns;
  b.flags = d.spec.timestamp_flags | (d.next_error_flag ? V4L2_BUF_FLAG_ERROR : 0u);
  d.next_error_flag = false;
  b.done_order = d.counter++;
  std::uint8_t* data = d.storage.data() + static_cast<std::size_t>(first) * d.buffer_size;
  std::memset(data, 0, d.buffer_size);
  std::memcpy(data, d.frame_bytes.data(), std::min(d.frame_bytes.size(), d.buffer_size));
}

bool FakeV4l2::next_event(std::uint64_t& when) const {
  bool any = false;
  for (const Device& d : devices_) {
    if (!d.streaming || !d.connected || d.stalled) continue;
    if (!any || d.next_frame_ns < when) when = d.next_frame_ns;
    any = true;
  }
  return any;
}

int FakeV4l2::poll(struct pollfd* fds, nfds_t count, int timeout_ms) {
  const std::uint64_t limit = now_ + static_cast<std::uint64_t>(timeout_ms < 0 ? 0 : timeout_ms) * 1000000ull;
  for (;;) {
    int ready = 0;
    for (nfds_t i = 0; i < count; ++i) {
      fds[i].revents = 0;
      Device* d = by_fd(fds[i].fd);
      if (d == nullptr) {
        fds[i].revents = POLLNVAL;
      } else if (!d->connected) {
        fds[i].revents = POLLERR | POLLHUP;
      } else if (d->dqbuf_errno != 0) {
        fds[i].revents = POLLERR;
      } else {
        for (int b = 0; b < d->buffer_count; ++b) {
          if (d->buffers[b].done) fds[i].revents = POLLIN | POLLRDNORM;
        }
      }
      ready += fds[i].revents != 0 ? 1 : 0;
    }
    if (ready > 0) return ready;
    std::uint64_t when = 0;
    if (!next_event(when) || when > limit) {
      now_ = std::max(now_, limit);
      return 0;
    }
    now_ = std::max(now_, when);
    for (Device& d : devices_) {
      if (d.streaming && d.connected && !d.stalled && d.next_frame_ns <= now_) produce(d);
    }
  }
}

void* FakeV4l2::mmap(std::size_t length, int fd, std::int64_t offset) {
  Device* d = by_fd(fd);
  const std::int64_t index = offset / kMapStride;
  if (d == nullptr || !d->connected || offset % kMapStride != 0 || index < 0 ||
      index >= d->buffer_count || length > d->buffer_size) {
    errno = EINVAL;
    return MAP_FAILED;
  }
  d->buffers[index].mapped = true;
  return d->storage.data() + static_cast<std::size_t>(index) * d->buffer_size;
}

int FakeV4l2::munmap(void* address, std::size_t /*length*/) {
  for (Device& d : devices_) {
    for (int i = 0; i < capacity::kMaxCaptureBuffers; ++i) {
      if (address == d.storage.data() + static_cast<std::size_t>(i) * d.buffer_size) {
        d.buffers[i].mapped = false;
        return 0;
      }
    }
  }
  errno = EINVAL;
  return -1;
}

}  // namespace test
}  // namespace moccd
