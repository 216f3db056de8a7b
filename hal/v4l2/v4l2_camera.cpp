#include "v4l2/v4l2_camera.hpp"

#include <fcntl.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace moccd {
namespace hal {
namespace {

constexpr std::uint64_t kNsPerSecond = 1000000000ull;

std::uint64_t interval_ns(const v4l2_fract& f) {
  if (f.denominator == 0) return 0;
  return static_cast<std::uint64_t>(f.numerator) * kNsPerSecond / f.denominator;
}

}  // namespace

Status V4l2Camera::fail(Status status, Message& error, const char* what) {
  const int code = errno;
  error.set("%s: %s: %s", device_, what, std::strerror(code));
  if (status == Status::kIoError && code == ENODEV) status = Status::kDeviceLost;
  close();
  return status;
}

Status V4l2Camera::open(V4l2System& system, const V4l2CameraSettings& settings,
                        int required_width, int required_height, Message& error) {
  close();
  system_ = &system;
  device_ = settings.device != nullptr ? settings.device : "";
  eof_offset_ns_ = settings.eof_to_start_of_exposure_ns;
  fault_errno_ = 0;
  fault_unsupported_ = false;
  fd_ = system.open(device_, O_RDWR | O_NONBLOCK);
  if (fd_ < 0) {
    const int code = errno;
    error.set("%s: open: %s", device_, std::strerror(code));
    return code == ENOENT || code == ENODEV || code == ENXIO ? Status::kDeviceLost
                                                             : Status::kIoError;
  }
  v4l2_capability cap{};
  if (system.ioctl(fd_, VIDIOC_QUERYCAP, &cap) < 0) {
    return fail(Status::kIoError, error, "VIDIOC_QUERYCAP");
  }
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_STREAMING) == 0 ||
      (caps & (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_VIDEO_CAPTURE_MPLANE)) == 0) {
    error.set("%s: not a streaming video capture device (caps 0x%08x)", device_,
              static_cast<unsigned>(caps));
    close();
    return Status::kUnsupported;
  }
  type_ = (caps & V4L2_CAP_VIDEO_CAPTURE) != 0 ? V4L2_BUF_TYPE_VIDEO_CAPTURE
                                               : V4L2_BUF_TYPE_VIDEO_CAPTURE_MPLANE;
  Status status = negotiate(settings, required_width, required_height, error);
  if (!ok(status)) return status;
  status = set_rate(settings, error);
  if (!ok(status)) return status;
  if (settings.buffers < 2 || settings.buffers > capacity::kMaxCaptureBuffers) {
    error.set("%s: %d buffers asked, 2 to %d possible", device_, settings.buffers,
              capacity::kMaxCaptureBuffers);
    close();
    return Status::kInvalidArgument;
  }
  status = map_buffers(settings.buffers, error);
  if (!ok(status)) return status;
  for (int i = 0; i < buffer_count_; ++i) {
    if (!queue(i)) return fail(Status::kIoError, error, "VIDIOC_QBUF");
  }
  return Status::kOk;
}

Status V4l2Camera::start_streaming(Message& error) {
  int type = static_cast<int>(type_);
  if (system_->ioctl(fd_, VIDIOC_STREAMON, &type) < 0) {
    return fail(Status::kIoError, error, "VIDIOC_STREAMON");
  }
  streaming_ = true;
  last_frame_ns_ = system_->monotonic_ns();
  return Status::kOk;
}

Status V4l2Camera::negotiate(const V4l2CameraSettings& settings, int required_width,
                             int required_height, Message& error) {
  const GreyFormat* wanted = nullptr;
  if (settings.fourcc != 0) {
    wanted = find_grey_format(settings.fourcc);
    if (wanted == nullptr) {
      error.set("%s: pixel format %s is not a supported grey format", device_,
                fourcc_text(settings.fourcc).text);
      close();
      return Status::kUnsupported;
    }
  } else {
    // The device's list, then our preference among what it offers.
    bool offered[16] = {};
    for (std::uint32_t index = 0; index < 256; ++index) {
      v4l2_fmtdesc desc{};
      desc.index = index;
      desc.type = type_;
      if (system_->ioctl(fd_, VIDIOC_ENUM_FMT, &desc) < 0) break;
      for (int f = 0; f < grey_format_count(); ++f) {
        if (grey_format(f).fourcc == desc.pixelformat) offered[f] = true;
      }
    }
    for (int f = 0; f < grey_format_count() && wanted == nullptr; ++f) {
      if (offered[f]) wanted = &grey_format(f);
    }
    if (wanted == nullptr) {
      error.set("%s: offers no grey format (GREY, Y10, Y10P, Y12, Y16)", device_);
      close();
      return Status::kUnsupported;
    }
  }
  int width = required_width > 0 ? required_width : settings.width;
  int height = required_height > 0 ? required_height : settings.height;
  v4l2_format fmt{};
  fmt.type = type_;
  if (width <= 0 || height <= 0) {
    if (system_->ioctl(fd_, VIDIOC_G_FMT, &fmt) < 0) {
      return fail(Status::kIoError, error, "VIDIOC_G_FMT");
    }
    width = static_cast<int>(multiplanar() ? fmt.fmt.pix_mp.width : fmt.fmt.pix.width);
    height = static_cast<int>(multiplanar() ? fmt.fmt.pix_mp.height : fmt.fmt.pix.height);
    fmt = v4l2_format{};
    fmt.type = type_;
  }
  if (multiplanar()) {
    fmt.fmt.pix_mp.width = static_cast<std::uint32_t>(width);
    fmt.fmt.pix_mp.height = static_cast<std::uint32_t>(height);
    fmt.fmt.pix_mp.pixelformat = wanted->fourcc;
    fmt.fmt.pix_mp.field = V4L2_FIELD_NONE;
    fmt.fmt.pix_mp.num_planes = 1;
  } else {
    fmt.fmt.pix.width = static_cast<std::uint32_t>(width);
    fmt.fmt.pix.height = static_cast<std::uint32_t>(height);
    fmt.fmt.pix.pixelformat = wanted->fourcc;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
  }
  if (system_->ioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) {
    return fail(Status::kFormatError, error, "VIDIOC_S_FMT");
  }
  const std::uint32_t got_fourcc =
      multiplanar() ? fmt.fmt.pix_mp.pixelformat : fmt.fmt.pix.pixelformat;
  const int got_width = static_cast<int>(multiplanar() ? fmt.fmt.pix_mp.width : fmt.fmt.pix.width);
  const int got_height =
      static_cast<int>(multiplanar() ? fmt.fmt.pix_mp.height : fmt.fmt.pix.height);
  const int planes = multiplanar() ? fmt.fmt.pix_mp.num_planes : 1;
  if (got_fourcc != wanted->fourcc || got_width != width || got_height != height || planes != 1) {
    error.set("%s: refused format %dx%d %s, offers %dx%d %s in %d plane(s)", device_, width,
              height, wanted->name, got_width, got_height, fourcc_text(got_fourcc).text, planes);
    close();
    return Status::kFormatError;
  }
  if (width > capacity::kMaxImageWidth || height > capacity::kMaxImageHeight) {
    error.set("%s: %dx%d exceeds the image capacity %dx%d", device_, width, height,
              capacity::kMaxImageWidth, capacity::kMaxImageHeight);
    close();
    return Status::kInvalidArgument;
  }
  format_ = wanted;
  width_ = width;
  height_ = height;
  bytes_per_line_ = multiplanar() ? fmt.fmt.pix_mp.plane_fmt[0].bytesperline
                                  : fmt.fmt.pix.bytesperline;
  if (bytes_per_line_ == 0) bytes_per_line_ = min_bytes_per_line(*format_, width_);
  return Status::kOk;
}

Status V4l2Camera::set_rate(const V4l2CameraSettings& settings, Message& error) {
  v4l2_streamparm parm{};
  parm.type = type_;
  const bool have_parm = system_->ioctl(fd_, VIDIOC_G_PARM, &parm) == 0;
  if (settings.interval_numerator == 0 || settings.interval_denominator == 0) {
    frame_interval_ns_ = have_parm ? interval_ns(parm.parm.capture.timeperframe) : 0;
    return Status::kOk;
  }
  v4l2_fract wanted{settings.interval_numerator, settings.interval_denominator};
  if (have_parm && (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0) {
    parm = v4l2_streamparm{};
    parm.type = type_;
    parm.parm.capture.timeperframe = wanted;
    if (system_->ioctl(fd_, VIDIOC_S_PARM, &parm) < 0) {
      return fail(Status::kFormatError, error, "VIDIOC_S_PARM");
    }
  }
  const std::uint64_t asked = interval_ns(wanted);
  const std::uint64_t got = have_parm ? interval_ns(parm.parm.capture.timeperframe) : asked;
  // Drivers round to their own clock; more than 1 % off is a different rate.
  const std::uint64_t diff = got > asked ? got - asked : asked - got;
  if (diff * 100 > asked) {
    error.set("%s: refused frame interval %u/%u s, runs at %u/%u s", device_,
              wanted.numerator, wanted.denominator, parm.parm.capture.timeperframe.numerator,
              parm.parm.capture.timeperframe.denominator);
    close();
    return Status::kFormatError;
  }
  frame_interval_ns_ = got;
  return Status::kOk;
}

void V4l2Camera::prepare(v4l2_buffer& buffer, v4l2_plane& plane, int index) const {
  buffer = v4l2_buffer{};
  plane = v4l2_plane{};
  buffer.type = type_;
  buffer.memory = V4L2_MEMORY_MMAP;
  buffer.index = static_cast<std::uint32_t>(index);
  if (multiplanar()) {
    buffer.m.planes = &plane;
    buffer.length = 1;
  }
}

Status V4l2Camera::map_buffers(int count, Message& error) {
  v4l2_requestbuffers request{};
  request.count = static_cast<std::uint32_t>(count);
  request.type = type_;
  request.memory = V4L2_MEMORY_MMAP;
  if (system_->ioctl(fd_, VIDIOC_REQBUFS, &request) < 0) {
    return fail(Status::kIoError, error, "VIDIOC_REQBUFS");
  }
  if (request.count < 2 || request.count > static_cast<std::uint32_t>(capacity::kMaxCaptureBuffers)) {
    error.set("%s: driver gave %u buffers, 2 to %d usable", device_, request.count,
              capacity::kMaxCaptureBuffers);
    close();
    return Status::kUnsupported;
  }
  buffer_count_ = static_cast<int>(request.count);
  for (int i = 0; i < buffer_count_; ++i) {
    v4l2_buffer buffer;
    v4l2_plane plane;
    prepare(buffer, plane, i);
    if (system_->ioctl(fd_, VIDIOC_QUERYBUF, &buffer) < 0) {
      return fail(Status::kIoError, error, "VIDIOC_QUERYBUF");
    }
    const std::size_t length = multiplanar() ? plane.length : buffer.length;
    const std::int64_t offset = multiplanar() ? plane.m.mem_offset : buffer.m.offset;
    void* address = system_->mmap(length, fd_, offset);
    if (address == MAP_FAILED) return fail(Status::kIoError, error, "mmap");
    buffers_[i].address = address;
    buffers_[i].length = length;
  }
  return Status::kOk;
}

bool V4l2Camera::queue(int index) {
  v4l2_buffer buffer;
  v4l2_plane plane;
  prepare(buffer, plane, index);
  if (system_->ioctl(fd_, VIDIOC_QBUF, &buffer) < 0) {
    fault_errno_ = errno;
    return false;
  }
  return true;
}

V4l2Camera::Poll V4l2Camera::dequeue(Message& error) {
  Poll result = Poll::kNothing;
  while (is_open() && !waiting_full()) {
    v4l2_buffer buffer;
    v4l2_plane plane;
    prepare(buffer, plane, 0);
    if (system_->ioctl(fd_, VIDIOC_DQBUF, &buffer) < 0) {
      if (errno == EAGAIN) return result;
      fault_errno_ = errno;
      error.set("%s: VIDIOC_DQBUF: %s", device_, std::strerror(fault_errno_));
      return Poll::kFault;
    }
    const int index = static_cast<int>(buffer.index);
    if (index < 0 || index >= buffer_count_) {
      fault_errno_ = EIO;
      error.set("%s: VIDIOC_DQBUF returned buffer %d of %d", device_, index, buffer_count_);
      return Poll::kFault;
    }
    if ((buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) != V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
      fault_unsupported_ = true;
      error.set("%s: buffer timestamps are not CLOCK_MONOTONIC (flags 0x%08x)", device_,
                static_cast<unsigned>(buffer.flags));
      return Poll::kFault;
    }
    std::uint32_t gap = 0;
    if (have_sequence_) gap = buffer.sequence - last_sequence_ - 1u;
    have_sequence_ = true;
    last_sequence_ = buffer.sequence;
    last_frame_ns_ = system_->monotonic_ns();
    if ((buffer.flags & V4L2_BUF_FLAG_ERROR) != 0) {
      // A corrupt frame: lost like a dropped one; its buffer goes straight back.
      error_drops_ += gap + 1u;
      if (!queue(index)) {
        error.set("%s: VIDIOC_QBUF: %s", device_, std::strerror(fault_errno_));
        return Poll::kFault;
      }
      continue;
    }
    WaitingFrame& frame = waiting_[(waiting_head_ + waiting_count_) % buffer_count_];
    frame.buffer = index;
    std::uint64_t stamp = static_cast<std::uint64_t>(buffer.timestamp.tv_sec) * kNsPerSecond +
                          static_cast<std::uint64_t>(buffer.timestamp.tv_usec) * 1000u;
    end_of_frame_ = (buffer.flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == V4L2_BUF_FLAG_TSTAMP_SRC_EOF;
    if (end_of_frame_) {
      stamp = stamp > eof_offset_ns_ ? stamp - eof_offset_ns_ : 0;
    }
    frame.timestamp_ns = stamp;
    frame.sequence = buffer.sequence;
    frame.arrival_ns = last_frame_ns_;
    frame.dropped_before = gap + error_drops_;
    error_drops_ = 0;
    const std::size_t used = multiplanar() ? plane.bytesused : buffer.bytesused;
    frame.data_offset = multiplanar() ? plane.data_offset : 0;
    frame.bytes_used = used > frame.data_offset ? used - frame.data_offset : 0;
    ++waiting_count_;
    result = Poll::kFrames;
  }
  return result;
}

const std::uint8_t* V4l2Camera::oldest_data() const {
  const WaitingFrame& frame = oldest();
  return static_cast<const std::uint8_t*>(buffers_[frame.buffer].address) + frame.data_offset;
}

bool V4l2Camera::requeue_oldest(Message& error) {
  if (waiting_count_ == 0) return true;
  const int index = waiting_[waiting_head_].buffer;
  waiting_head_ = (waiting_head_ + 1) % buffer_count_;
  --waiting_count_;
  if (!queue(index)) {
    error.set("%s: VIDIOC_QBUF: %s", device_, std::strerror(fault_errno_));
    return false;
  }
  return true;
}

Status V4l2Camera::fault_status() const {
  if (fault_unsupported_) return Status::kUnsupported;
  return fault_errno_ == ENODEV ? Status::kDeviceLost : Status::kIoError;
}

void V4l2Camera::close() {
  if (fd_ >= 0 && system_ != nullptr) {
    if (streaming_) {
      int type = static_cast<int>(type_);
      system_->ioctl(fd_, VIDIOC_STREAMOFF, &type);
    }
    for (int i = 0; i < buffer_count_; ++i) {
      if (buffers_[i].address != nullptr) system_->munmap(buffers_[i].address, buffers_[i].length);
    }
    v4l2_requestbuffers release{};
    release.type = type_;
    release.memory = V4L2_MEMORY_MMAP;
    system_->ioctl(fd_, VIDIOC_REQBUFS, &release);
    system_->close(fd_);
  }
  for (Mapping& mapping : buffers_) mapping = Mapping{};
  fd_ = -1;
  streaming_ = false;
  buffer_count_ = 0;
  waiting_head_ = 0;
  waiting_count_ = 0;
  have_sequence_ = false;
  error_drops_ = 0;
}

}  // namespace hal
}  // namespace moccd
