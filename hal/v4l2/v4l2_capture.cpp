#include "v4l2/v4l2_capture.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace moccd {
namespace hal {
namespace {

constexpr std::uint64_t kNsPerMs = 1000000ull;
constexpr std::uint64_t kFallbackIntervalNs = 1000000000ull / 30;  // devices that report no rate

}  // namespace

void V4l2CaptureConfig::set_device(int camera, const char* path) {
  std::snprintf(cameras[camera].device, sizeof cameras[camera].device, "%s", path);
}

V4l2Capture::V4l2Capture(const V4l2CaptureConfig& config, V4l2System& system)
    : config_(config), system_(system) {
  if (config_.camera_count < 0) config_.camera_count = 0;
  if (config_.camera_count > capacity::kMaxCameras) config_.camera_count = capacity::kMaxCameras;
}

V4l2CameraSettings V4l2Capture::settings(int camera) const {
  V4l2CameraSettings s;
  s.device = config_.cameras[camera].device;
  s.fourcc = config_.cameras[camera].fourcc;
  s.width = config_.cameras[camera].width;
  s.height = config_.cameras[camera].height;
  s.interval_numerator = config_.interval_numerator;
  s.interval_denominator = config_.interval_denominator;
  s.buffers = config_.buffers_per_camera;
  s.eof_to_start_of_exposure_ns = config_.eof_to_start_of_exposure_ns;
  return s;
}

Status V4l2Capture::start() {
  stop();
  stats_ = CaptureStats{};
  frame_index_ = 0;
  pending_ = Status::kOk;
  if (config_.camera_count < 1) {
    error_.set("v4l2: no camera configured");
    return Status::kInvalidArgument;
  }
  int widths[capacity::kMaxCameras] = {};
  int heights[capacity::kMaxCameras] = {};
  std::uint64_t interval = 0;
  for (int c = 0; c < config_.camera_count; ++c) {
    const Status status = cameras_[c].open(system_, settings(c), 0, 0, error_);
    if (!ok(status)) {
      stop();
      return status;
    }
    widths[c] = pool_width_[c] = cameras_[c].width();
    heights[c] = pool_height_[c] = cameras_[c].height();
    if (cameras_[c].frame_interval_ns() > interval) interval = cameras_[c].frame_interval_ns();
    state_[c] = State::kStreaming;
    lost_[c] = 0;
  }
  // Streaming starts only once every camera is ready, so free-running sensors start in step.
  for (int c = 0; c < config_.camera_count; ++c) {
    const Status status = cameras_[c].start_streaming(error_);
    if (!ok(status)) {
      stop();
      return status;
    }
  }
  if (interval == 0) interval = kFallbackIntervalNs;
  rules_ = pairing_rules_with_defaults(config_.pairing, config_.tolerance_ns, config_.partner_timeout_ns,
                                       config_.min_cameras_per_set, config_.camera_count, interval);
  const Status status = pool_.allocate(config_.camera_count, widths, heights, error_);
  if (!ok(status)) {
    stop();
    return status;
  }
  started_ = true;
  return Status::kOk;
}

void V4l2Capture::stop() {
  for (int c = 0; c < capacity::kMaxCameras; ++c) {
    cameras_[c].close();
    state_[c] = State::kFailed;
  }
  started_ = false;
}

void V4l2Capture::release(const FrameSet* frames) { pool_.give_back(frames); }

Status V4l2Capture::fault(int camera, std::uint64_t now_ns) {
  const Status status = cameras_[camera].fault_status();
  cameras_[camera].close();
  state_[camera] = State::kFailed;
  retry_at_ns_[camera] = now_ns + static_cast<std::uint64_t>(config_.reopen_interval_ms) * kNsPerMs;
  lost_[camera] = 0;
  ++stats_.errors;
  return status;
}

void V4l2Capture::reopen_failed(std::uint64_t now_ns) {
  for (int c = 0; c < config_.camera_count; ++c) {
    if (state_[c] != State::kFailed || now_ns < retry_at_ns_[c]) continue;
    // A camera that returns must fit the pool it had: same size. Failed attempts stay quiet; the
    // fault that closed it was reported.
    Message ignored;
    if (ok(cameras_[c].open(system_, settings(c), pool_width_[c], pool_height_[c], ignored)) &&
        ok(cameras_[c].start_streaming(ignored))) {
      state_[c] = State::kStreaming;
    } else {
      retry_at_ns_[c] = now_ns + static_cast<std::uint64_t>(config_.reopen_interval_ms) * kNsPerMs;
    }
  }
}

Status V4l2Capture::check_stalls(std::uint64_t now_ns) {
  const std::uint64_t limit = static_cast<std::uint64_t>(config_.camera_timeout_ms) * kNsPerMs;
  for (int c = 0; c < config_.camera_count; ++c) {
    if (state_[c] != State::kStreaming) continue;
    if (now_ns - cameras_[c].last_frame_ns() > limit) {
      state_[c] = State::kStalled;
      ++stats_.errors;
      error_.set("%s: no frame for %d ms", config_.cameras[c].device, config_.camera_timeout_ms);
      return Status::kTimeout;
    }
  }
  return Status::kOk;
}

bool V4l2Capture::deliver(unsigned mask, const FrameSet** frames, Status& status) {
  FrameSet* set = pool_.borrow();
  const std::uint64_t now = system_.monotonic_ns();
  status = Status::kOk;
  std::uint64_t earliest = 0;
  std::uint64_t latest = 0;
  bool any = false;
  for (int c = 0; c < config_.camera_count; ++c) {
    CameraFrame* frame = set != nullptr ? &set->cameras[c] : nullptr;
    if (frame != nullptr) frame->present = false;
    if ((mask & (1u << c)) == 0) continue;
    V4l2Camera& camera = cameras_[c];
    const WaitingFrame& waiting = camera.oldest();
    stats_.frames_dropped += waiting.dropped_before;
    if (frame == nullptr) {
      // Every slot is borrowed: the consumer is behind, this instant is lost.
      ++stats_.frames_dropped;
      lost_[c] += waiting.dropped_before + 1;
    } else {
      ImageBuffer image = pool_.buffer(set, c);
      if (convert_grey(*camera.format(), camera.oldest_data(), waiting.bytes_used,
                       camera.bytes_per_line(), image)) {
        frame->present = true;
        frame->image.max_value = image.max_value;
        frame->timestamp_ns = waiting.timestamp_ns;
        frame->sequence = waiting.sequence;
        frame->dropped_before = lost_[c] + waiting.dropped_before;
        lost_[c] = 0;
        if (!any || waiting.timestamp_ns < earliest) earliest = waiting.timestamp_ns;
        if (!any || waiting.timestamp_ns > latest) latest = waiting.timestamp_ns;
        any = true;
      } else {
        // A short buffer (bytesused below the negotiated image): lost like a dropped frame.
        ++stats_.frames_dropped;
        lost_[c] += waiting.dropped_before + 1;
      }
    }
    if (!camera.requeue_oldest(error_)) status = fault(c, now);
  }
  if (set == nullptr) return false;
  if (!any) {
    pool_.give_back(set);
    return false;
  }
  set->frame_index = frame_index_++;
  set->timestamp_ns = earliest;
  set->skew_ns = static_cast<std::int64_t>(latest - earliest);
  ++stats_.sets_delivered;
  if (set->present_count() < config_.camera_count) ++stats_.incomplete_sets;
  *frames = set;
  return true;
}

Status V4l2Capture::discard(unsigned mask) {
  Status status = Status::kOk;
  for (int c = 0; c < config_.camera_count; ++c) {
    if ((mask & (1u << c)) == 0) continue;
    const WaitingFrame& waiting = cameras_[c].oldest();
    stats_.frames_dropped += waiting.dropped_before;
    ++stats_.unpaired_frames;
    lost_[c] += waiting.dropped_before + 1;
    if (!cameras_[c].requeue_oldest(error_)) status = fault(c, system_.monotonic_ns());
  }
  return status;
}

std::uint64_t V4l2Capture::next_wake(std::uint64_t deadline_ns, std::uint64_t pairing_ns) const {
  std::uint64_t wake = deadline_ns;
  if (pairing_ns != 0 && pairing_ns < wake) wake = pairing_ns;
  const std::uint64_t limit = static_cast<std::uint64_t>(config_.camera_timeout_ms) * kNsPerMs;
  for (int c = 0; c < config_.camera_count; ++c) {
    std::uint64_t t = 0;
    if (state_[c] == State::kStreaming) t = cameras_[c].last_frame_ns() + limit + 1;
    if (state_[c] == State::kFailed) t = retry_at_ns_[c];
    if (t != 0 && t < wake) wake = t;
  }
  return wake;
}

Status V4l2Capture::wait_and_dequeue(std::uint64_t wake_ns) {
  pollfd fds[capacity::kMaxCameras];
  int owner[capacity::kMaxCameras];
  nfds_t count = 0;
  for (int c = 0; c < config_.camera_count; ++c) {
    if (!cameras_[c].is_open()) continue;
    fds[count] = pollfd{cameras_[c].fd(), POLLIN, 0};
    owner[count] = c;
    ++count;
  }
  const std::uint64_t now = system_.monotonic_ns();
  const std::uint64_t wait_ns = wake_ns > now ? wake_ns - now : 0;
  const int wait_ms = static_cast<int>((wait_ns + kNsPerMs - 1) / kNsPerMs);
  const int ready = system_.poll(count > 0 ? fds : nullptr, count, wait_ms);
  if (ready < 0) {
    if (errno == EINTR) return Status::kOk;
    const int code = errno;
    error_.set("v4l2: poll: %s", std::strerror(code));
    ++stats_.errors;
    return Status::kIoError;
  }
  for (nfds_t i = 0; i < count && ready > 0; ++i) {
    if (fds[i].revents == 0) continue;
    const int c = owner[i];
    const V4l2Camera::Poll got = cameras_[c].dequeue(error_);
    if (got == V4l2Camera::Poll::kFault) return fault(c, system_.monotonic_ns());
    if (got == V4l2Camera::Poll::kFrames && state_[c] == State::kStalled) {
      state_[c] = State::kStreaming;
    }
    if (got == V4l2Camera::Poll::kNothing &&
        (fds[i].revents & (POLLERR | POLLHUP | POLLNVAL)) != 0 && !cameras_[c].waiting_full()) {
      // The driver flags an error but has nothing to dequeue: a queue in error state.
      error_.set("%s: poll reports an error (revents 0x%x)", config_.cameras[c].device,
                 static_cast<unsigned>(fds[i].revents));
      cameras_[c].set_fault((fds[i].revents & POLLHUP) != 0 ? ENODEV : EIO);
      return fault(c, system_.monotonic_ns());
    }
  }
  return Status::kOk;
}

Status V4l2Capture::acquire(const FrameSet** frames, int timeout_ms) {
  if (frames == nullptr || !started_) {
    error_.set("v4l2: acquire %s", started_ ? "without an output" : "before start");
    return Status::kInvalidArgument;
  }
  *frames = nullptr;
  if (!ok(pending_)) {
    const Status status = pending_;
    pending_ = Status::kOk;
    return status;
  }
  const std::uint64_t deadline =
      system_.monotonic_ns() + static_cast<std::uint64_t>(timeout_ms > 0 ? timeout_ms : 0) * kNsPerMs;
  for (;;) {
    std::uint64_t now = system_.monotonic_ns();
    reopen_failed(now);
    Status status = check_stalls(now);
    if (!ok(status)) return status;

    std::uint64_t pairing_wake = 0;
    for (;;) {
      PairingHead heads[capacity::kMaxCameras];
      for (int c = 0; c < config_.camera_count; ++c) {
        const V4l2Camera& camera = cameras_[c];
        heads[c].expected = state_[c] == State::kStreaming;
        heads[c].has_frame = camera.waiting_count() > 0;
        heads[c].queue_full = camera.waiting_full();
        if (heads[c].has_frame) {
          heads[c].timestamp_ns = camera.oldest().timestamp_ns;
          heads[c].sequence = camera.oldest().sequence;
          heads[c].arrival_ns = camera.oldest().arrival_ns;
        }
      }
      const PairingDecision decision =
          decide_pairing(heads, config_.camera_count, rules_, system_.monotonic_ns());
      if (decision.kind == PairingDecision::kWait) {
        pairing_wake = decision.wait_until_ns;
        break;
      }
      if (decision.kind == PairingDecision::kDiscard) {
        status = discard(decision.camera_mask);
        if (!ok(status)) return status;
        continue;
      }
      const bool delivered = deliver(decision.camera_mask, frames, status);
      if (delivered) {
        // A requeue fault after a good set: the set goes out, the fault with the next call.
        pending_ = status;
        return Status::kOk;
      }
      if (!ok(status)) return status;
    }

    now = system_.monotonic_ns();
    if (now >= deadline) {
      error_.set("v4l2: no frame set within %d ms", timeout_ms);
      return Status::kTimeout;
    }
    status = wait_and_dequeue(next_wake(deadline, pairing_wake));
    if (!ok(status)) return status;
  }
}

}  // namespace hal
}  // namespace moccd
