#include "libcamera/completed_requests.hpp"

#include <time.h>

#include <chrono>

namespace moccd {
namespace hal {
namespace {

constexpr std::uint64_t kNsPerMs = 1000000ull;

std::uint64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(t.tv_nsec);
}

}  // namespace

void CompletedRequests::reset(int camera_count, const RequestCamera cameras[], const PairingRules& rules,
                              int camera_timeout_ms, FramePool& pool, RequestRequeue& requeue) {
  std::lock_guard<std::mutex> lock(mutex_);
  count_ = camera_count < capacity::kMaxCameras ? camera_count : capacity::kMaxCameras;
  rules_ = rules;
  camera_timeout_ms_ = camera_timeout_ms;
  camera_timeout_ns_ = static_cast<std::uint64_t>(camera_timeout_ms) * kNsPerMs;
  pool_ = &pool;
  requeue_ = &requeue;
  frame_index_ = 0;
  const std::uint64_t now = monotonic_ns();
  for (int c = 0; c < capacity::kMaxCameras; ++c) {
    cameras_[c] = Camera{};
    if (c >= count_) continue;
    cameras_[c].stream = cameras[c];
    cameras_[c].last_frame_ns = now;
  }
}

void CompletedRequests::started() {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t now = monotonic_ns();
  for (int c = 0; c < count_; ++c) cameras_[c].last_frame_ns = now;
}

void CompletedRequests::complete(int camera, const RequestOutcome& outcome) {
  if (camera < 0 || camera >= count_) return;
  Camera& cam = cameras_[camera];
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (outcome.kind == RequestOutcome::Kind::kCancelled) {
      ++cam.cancelled;
    } else {
      ++cam.completions;
      const int size = cam.stream.buffer_count;
      if (cam.count < size) {
        cam.queue[(cam.head + cam.count) % size] = Waiting{outcome, monotonic_ns()};
        ++cam.count;
      }
    }
  }
  ready_.notify_all();
}

void CompletedRequests::disconnect(int camera) {
  if (camera < 0 || camera >= count_) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cameras_[camera].disconnected = true;
  }
  ready_.notify_all();
}

bool CompletedRequests::can_stop(int camera, bool node_removed, std::uint64_t silence_ns) {
  if (camera < 0 || camera >= count_) return true;
  Camera& cam = cameras_[camera];
  std::unique_lock<std::mutex> lock(mutex_);
  if (cam.disconnected) return false;
  if (!node_removed) return true;
  // A device that still streams completes a frame within a few intervals; a removed one never.
  const std::uint64_t seen = cam.completions;
  ready_.wait_for(lock, std::chrono::nanoseconds(silence_ns),
                  [&] { return cam.completions != seen || cam.disconnected; });
  return cam.completions != seen && !cam.disconnected;
}

Status CompletedRequests::take_fault(std::uint64_t now_ns, Message& error, CaptureStats& stats) {
  for (int c = 0; c < count_; ++c) {
    Camera& cam = cameras_[c];
    if (cam.disconnected && !cam.lost) {
      cam.lost = true;
      ++stats.errors;
      error.set("%s: camera disconnected", cam.stream.id);
      return Status::kDeviceLost;
    }
    if (cam.cancelled > 0 && !cam.cancel_reported) {
      cam.cancel_reported = true;
      cam.lost = true;
      ++stats.errors;
      error.set("%s: libcamera cancelled a request (the device did not take it)", cam.stream.id);
      return Status::kIoError;
    }
    if (!cam.lost && !cam.stalled && cam.count == 0 && now_ns - cam.last_frame_ns > camera_timeout_ns_) {
      cam.stalled = true;
      ++stats.errors;
      error.set("%s: no frame for %d ms", cam.stream.id, camera_timeout_ms_);
      return Status::kTimeout;
    }
  }
  return Status::kOk;
}

Status CompletedRequests::acquire(const FrameSet** frames, int timeout_ms, Message& error,
                                  CaptureStats& stats) {
  *frames = nullptr;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  FrameSet* set = nullptr;
  std::uint64_t earliest = 0;
  std::uint64_t latest = 0;
  for (;;) {
    Waiting taken[capacity::kMaxCameras];
    unsigned mask = 0;
    bool deliver = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      for (;;) {
        const std::uint64_t now = monotonic_ns();
        const Status fault = take_fault(now, error, stats);
        if (!ok(fault)) return fault;
        PairingHead heads[capacity::kMaxCameras];
        for (int c = 0; c < count_; ++c) {
          const Camera& cam = cameras_[c];
          heads[c].expected = !cam.lost && !cam.stalled;
          heads[c].has_frame = cam.count > 0;
          heads[c].queue_full = cam.count >= cam.stream.buffer_count - 1;
          if (!heads[c].has_frame) continue;
          const Waiting& head = cam.queue[cam.head];
          heads[c].timestamp_ns = head.outcome.timestamp_ns;
          heads[c].sequence = head.outcome.sequence;
          heads[c].arrival_ns = head.arrival_ns;
        }
        const PairingDecision decision = decide_pairing(heads, count_, rules_, now);
        if (decision.kind != PairingDecision::kWait) {
          mask = decision.camera_mask;
          deliver = decision.kind == PairingDecision::kDeliver;
          for (int c = 0; c < count_; ++c) {
            if ((mask & (1u << c)) == 0) continue;
            Camera& cam = cameras_[c];
            taken[c] = cam.queue[cam.head];
            cam.head = (cam.head + 1) % cam.stream.buffer_count;
            --cam.count;
          }
          break;
        }
        auto wake = deadline;
        if (decision.anchor >= 0 && decision.wait_until_ns > now) {
          const auto pairing = std::chrono::steady_clock::now() +
                               std::chrono::nanoseconds(decision.wait_until_ns - now);
          if (pairing < wake) wake = pairing;
        }
        if (std::chrono::steady_clock::now() >= deadline) {
          error.set("libcamera: no frame set within %d ms", timeout_ms);
          return Status::kTimeout;
        }
        ready_.wait_until(lock, wake);
      }
    }

    // Outside the lock: convert the taken frames, then hand their requests back to libcamera.
    set = deliver ? pool_->borrow() : nullptr;
    earliest = 0;
    latest = 0;
    bool any = false;
    bool requeue_failed = false;
    for (int c = 0; c < count_; ++c) {
      if (set != nullptr) set->cameras[c].present = false;
      if ((mask & (1u << c)) == 0) continue;
      Camera& cam = cameras_[c];
      const RequestOutcome& done = taken[c].outcome;
      const std::uint32_t gap = cam.have_sequence ? done.sequence - cam.last_sequence - 1u : 0u;
      cam.have_sequence = true;
      cam.last_sequence = done.sequence;
      cam.last_frame_ns = taken[c].arrival_ns;
      cam.stalled = false;
      stats.frames_dropped += gap;
      const int index = done.buffer;
      bool used = false;
      if (set != nullptr && done.kind == RequestOutcome::Kind::kFrame && index >= 0 &&
          index < cam.stream.buffer_count) {
        ImageBuffer image = pool_->buffer(set, c);
        if (convert_grey(*cam.stream.format, cam.stream.buffers[index], done.bytes_used,
                         cam.stream.stride, image)) {
          CameraFrame& f = set->cameras[c];
          f.present = true;
          f.image.max_value = image.max_value;
          f.timestamp_ns = done.timestamp_ns;
          f.sequence = done.sequence;
          f.dropped_before = cam.lost_frames + gap;
          cam.lost_frames = 0;
          earliest = any && earliest < done.timestamp_ns ? earliest : done.timestamp_ns;
          latest = any && latest > done.timestamp_ns ? latest : done.timestamp_ns;
          any = true;
          used = true;
        }
      }
      if (!used) {
        cam.lost_frames += gap + 1;
        if (!deliver) {
          ++stats.unpaired_frames;
        } else {
          ++stats.frames_dropped;  // pool full, a failed frame or a short buffer
        }
      }
      if (!requeue_->requeue(c, index) && !cam.lost) {
        cam.lost = true;
        ++stats.errors;
        error.set("%s: cannot queue a request", cam.stream.id);
        requeue_failed = true;  // the other cameras' requests still go back
      }
    }
    if (requeue_failed) {
      if (set != nullptr) pool_->give_back(set);
      return Status::kIoError;
    }
    if (set != nullptr && any) break;
    // Nothing to hand out from this decision (unpaired, or the pool full): wait on.
    if (set != nullptr) pool_->give_back(set);
  }
  set->frame_index = frame_index_++;
  set->timestamp_ns = earliest;
  set->skew_ns = static_cast<std::int64_t>(latest - earliest);
  ++stats.sets_delivered;
  if (set->present_count() < count_) ++stats.incomplete_sets;
  *frames = set;
  return Status::kOk;
}

}  // namespace hal
}  // namespace moccd
