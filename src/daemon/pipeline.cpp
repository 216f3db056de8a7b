#include "daemon/pipeline.hpp"

#include <time.h>

#include <cinttypes>
#include <cstdio>

#include "daemon/health_rules.hpp"
#include "daemon/track_datagram.hpp"

namespace moccd {
namespace daemon {

std::uint64_t monotonic_ns() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(t.tv_nsec);
}

namespace {
// How long a waiting thread sleeps before it looks at the stop flag again.
constexpr int kPollMs = 20;
}  // namespace

Pipeline::~Pipeline() {
  request_stop();
  join();
}

Status Pipeline::init(const DaemonConfig& config, hal::CaptureSource& source, bool live_timestamps,
                      const Rig& rig, const PersonDimensions& person, const Phi& initial_pose,
                      const StreamKey& key, std::uint64_t session, Message& error) {
  config_ = config;
  source_ = &source;
  if (const Status s = follow_pairing(error); !ok(s)) return s;
  live_timestamps_ = live_timestamps;
  lockstep_ = config.hal == HalKind::kFile && config.pacing == Pacing::kLockstep;
  session_ = session;
  stall_ns_ = static_cast<std::uint64_t>(config.stall_timeout_ms) * 1000000ull;
  if (!frames_signal_.valid() || !space_signal_.valid() || !poses_signal_.valid() || !finished_.valid()) {
    error.set("eventfd: cannot create the pipeline's wake-ups");
    return Status::kIoError;
  }
  if (rig.camera_count != source.camera_count()) {
    error.set("the rig has %d cameras, the capture source %d", rig.camera_count, source.camera_count());
    return Status::kInvalidArgument;
  }
  Message why;
  Status status = tracker_.init(config.tracker, rig, person, initial_pose, why);
  if (!ok(status)) {
    error.set("tracker: %s", why.c_str());
    return status;
  }
  sockaddr_in destination;
  status = parse_destination(config.destination, destination, why);
  if (ok(status)) status = sender_.open(destination, key, why);
  if (!ok(status)) {
    error.set("output.destination: %s", why.c_str());
    return status;
  }
  return Status::kOk;
}

// The camera screen follows the source's pairing tolerance unless health.max_skew_ms is given,
// and that may not be tighter (check_max_skew says why). A source knows its tolerance from its
// configuration (the file HAL) or once started (a streaming backend): init() and start() ask.
Status Pipeline::follow_pairing(Message& error) {
  const std::uint64_t tolerance_ns = source_->pairing_tolerance_ns();
  if (tolerance_ns != 0) {
    const Status status = check_max_skew(config_, tolerance_ns, error);
    if (!ok(status)) return status;
  }
  screen_ = hal::CameraScreen(config_.screen, tolerance_ns);
  return Status::kOk;
}

Status Pipeline::start(Message& error) {
  const Status status = source_->start();
  if (!ok(status)) {
    error.set("capture: %s", source_->last_error().c_str());
    return status;
  }
  // A streaming backend's pairing tolerance comes from the rate it negotiated at start.
  if (const Status s = follow_pairing(error); !ok(s)) {
    source_->stop();
    return s;
  }
  started_ = true;
  last_result_ns_ = monotonic_ns();
  last_arrival_ns_.store(last_result_ns_);
  tracking_turn_ns_.store(last_result_ns_);
  output_turn_ns_.store(last_result_ns_);
  worker_count_ = config_.parallel_instances ? tracker_.instance_count() - 1 : 0;
  for (int i = 0; i < worker_count_; ++i) workers_[i] = std::thread(&Pipeline::worker_loop, this, i + 1);
  output_thread_ = std::thread(&Pipeline::output_loop, this);
  tracking_thread_ = std::thread(&Pipeline::tracking_loop, this);
  capture_thread_ = std::thread(&Pipeline::capture_loop, this);
  return Status::kOk;
}

void Pipeline::request_stop() { stop_.store(true, std::memory_order_release); }

void Pipeline::join() {
  if (capture_thread_.joinable()) capture_thread_.join();
  if (tracking_thread_.joinable()) tracking_thread_.join();
  if (output_thread_.joinable()) output_thread_.join();
  {
    std::lock_guard<std::mutex> lock(round_mutex_);
    workers_quit_ = true;
  }
  round_start_.notify_all();
  for (int i = 0; i < worker_count_; ++i)
    if (workers_[i].joinable()) workers_[i].join();
  if (started_) source_->stop();
  started_ = false;
}

void Pipeline::release_returned() {
  const hal::FrameSet* set = nullptr;
  while (returns_.pop(set)) source_->release(set);
}

void Pipeline::capture_loop() {
  CameraLossAlerts camera_losses(config_.camera_back_sets);
  std::uint64_t errors_seen = source_->stats().errors;
  while (!stop_.load(std::memory_order_acquire)) {
    release_returned();
    // Lockstep: the next set is read only when the previous one's result has gone out, so that
    // the latency measured from acquisition is the pipeline's and not a wait in the ring, and so
    // that an alert raised on reading a set follows every earlier frame's datagram (when the
    // tracker alone had finished, a loaded output thread was up to five datagrams behind the alert).
    if (lockstep_ && frames_captured_.load(std::memory_order_acquire) !=
                        poses_published_.load(std::memory_order_acquire)) {
      // The source is not asked while the tracker works, so its silence says nothing about the
      // cameras: a slow tracker is a tracking stall, not a camera lost.
      last_arrival_ns_.store(monotonic_ns(), std::memory_order_release);
      space_signal_.wait(kPollMs);
      continue;
    }
    const hal::FrameSet* set = nullptr;
    const Status status = source_->acquire(&set, kPollMs * 5);
    const hal::CaptureStats stats = source_->stats();
    source_dropped_.store(stats.frames_dropped, std::memory_order_relaxed);
    incomplete_sets_.store(stats.incomplete_sets, std::memory_order_relaxed);
    // A backend's per-camera timeout (a camera silent for its camera_timeout_ms, named in
    // last_error()) is a kTimeout that counts a source error; an acquire that only waited out its
    // own timeout counts none. The first is a camera fault like any other.
    const bool camera_timeout = status == Status::kTimeout && stats.errors != errors_seen;
    errors_seen = stats.errors;
    if (status == Status::kEndOfStream) break;
    if (status == Status::kTimeout && !camera_timeout) continue;
    if (!ok(status) || set == nullptr) {
      capture_errors_.fetch_add(1, std::memory_order_relaxed);
      camera_alert_.store(true, std::memory_order_release);
      continue;
    }
    const std::uint64_t now = monotonic_ns();
    last_arrival_ns_.store(now, std::memory_order_release);
    frames_captured_.fetch_add(1, std::memory_order_relaxed);
    // A camera of the tracker's mask that delivered before and does not now: it died or went
    // dark. The stream says lost at once (once per loss, health_rules.hpp); the tracker then
    // decides on the cameras left.
    std::uint32_t present = 0;
    for (int c = 0; c < set->camera_count; ++c)
      if (set->cameras[c].present) present |= 1u << c;
    if (camera_losses.on_set(present, config_.tracker.camera_mask))
      camera_alert_.store(true, std::memory_order_release);

    const FrameItem item{set, now};
    if (!frames_.push(item)) {
      source_->release(set);
      frames_dropped_.fetch_add(1, std::memory_order_relaxed);
      continue;
    }
    frames_signal_.notify();
  }
  // The end marker must get through; the tracking thread keeps consuming until it sees it.
  while (!frames_.push(FrameItem{nullptr, 0})) {
    release_returned();
    space_signal_.wait(kPollMs);
  }
  frames_signal_.notify();
  while (!tracking_done_.load(std::memory_order_acquire)) {
    release_returned();
    space_signal_.wait(kPollMs);
  }
  release_returned();
}

void Pipeline::worker_loop(int instance) {
  std::uint64_t seen = 0;
  for (;;) {
    const ImageView* images = nullptr;
    {
      std::unique_lock<std::mutex> lock(round_mutex_);
      round_start_.wait(lock, [&] { return workers_quit_ || round_ != seen; });
      if (workers_quit_) return;
      seen = round_;
      images = round_images_;
    }
    tracker_.measure(instance, images);
    {
      std::lock_guard<std::mutex> lock(round_mutex_);
      --round_pending_;
    }
    round_done_.notify_one();
  }
}

void Pipeline::track(const hal::FrameSet& set, std::uint64_t acquired_ns, PoseItem& item) {
  // The camera screen (hal/camera_screen.hpp) leaves out a camera exposed apart from the others,
  // frozen (its image repeats the previous one) or without spatial structure (noise, constant):
  // the tracker sees it as missing and never reports tracking on it. The tracker's time is that
  // of the cameras kept.
  screen_.screen(set, screened_);
  if (screened_.frozen > 0) frozen_images_.fetch_add(screened_.frozen, std::memory_order_relaxed);
  if (screened_.skewed > 0) skewed_images_.fetch_add(screened_.skewed, std::memory_order_relaxed);
  if (screened_.unstructured > 0) unstructured_images_.fetch_add(screened_.unstructured, std::memory_order_relaxed);
  const ImageView* images = screened_.images;
  const std::uint64_t timestamp_ns = screened_.timestamp_ns;
  TrackOutput out;
  if (worker_count_ == 0) {
    tracker_.step(set.frame_index, timestamp_ns, images, out);
  } else {
    tracker_.predict(timestamp_ns);
    {
      std::lock_guard<std::mutex> lock(round_mutex_);
      round_images_ = images;
      round_pending_ = worker_count_;
      ++round_;
    }
    round_start_.notify_all();
    tracker_.measure(0, images);
    {
      std::unique_lock<std::mutex> lock(round_mutex_);
      round_done_.wait(lock, [&] { return round_pending_ == 0; });
    }
    tracker_.conclude(set.frame_index, timestamp_ns, images, out);
  }
  to_datagram(out, item.pose);
  // A capture cannot end after the daemon acquired it: a stamp later than that says the camera's
  // clock or its end-of-frame offset (v4l2.eof_offset_ms) is wrong. Such a frame's latency is
  // taken from acquisition, and the frame counted, rather than wrapping below zero.
  const bool stamp_usable = live_timestamps_ && set.timestamp_ns <= acquired_ns;
  if (live_timestamps_ && !stamp_usable) stamps_ahead_.fetch_add(1, std::memory_order_relaxed);
  item.start_ns = stamp_usable ? set.timestamp_ns : acquired_ns;
  item.end = false;
}

void Pipeline::tracking_loop() {
  PoseItem item;
  for (;;) {
    tracking_turn_ns_.store(monotonic_ns(), std::memory_order_relaxed);
    FrameItem frame;
    if (!frames_.pop(frame)) {
      frames_signal_.wait(kPollMs);
      continue;
    }
    space_signal_.notify();
    if (frame.set == nullptr) break;
    if (tracking_hook_ != nullptr) tracking_hook_(tracking_hook_context_, frame.set->frame_index);
    track(*frame.set, frame.acquired_ns, item);
    // The set goes back before the result goes out: the pool slot is free again at once.
    while (!returns_.push(frame.set)) space_signal_.wait(1);
    frames_tracked_.fetch_add(1, std::memory_order_release);
    space_signal_.notify();
    // A lockstep replay promises every frame's result: it waits for the output thread instead of
    // dropping a result when the pose ring is full (a loaded machine lost 15 of 2,000 that way).
    if (lockstep_) {
      while (!poses_.push(item)) poses_signal_.wait(1);
      poses_signal_.notify();
    } else if (poses_.push(item)) {
      poses_signal_.notify();
    } else {
      pose_ring_drops_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  item.end = true;
  while (!poses_.push(item)) poses_signal_.wait(1);
  poses_signal_.notify();
  tracking_done_.store(true, std::memory_order_release);
  space_signal_.notify();
}

void Pipeline::publish(PoseDatagram& pose) {
  pose.session = session_;
  pose.sequence = sequence_.load(std::memory_order_relaxed) + 1;
  pose.publish_ns = monotonic_ns();
  if (sender_.send(pose)) {
    sequence_.store(pose.sequence, std::memory_order_relaxed);
  } else {
    // The sequence number is not spent on a datagram that never left, so the stream stays gap-free.
    send_failures_.fetch_add(1, std::memory_order_relaxed);
  }
}

void Pipeline::send_alert(StreamAlert alert, std::uint64_t now_ns) {
  PoseDatagram pose;  // state lost, no valid pose
  pose.alert = static_cast<std::uint8_t>(alert);
  pose.frame_index = last_frame_index_;
  pose.capture_ns = last_capture_ns_;
  publish(pose);
  state_.store(pose.state, std::memory_order_relaxed);
  last_alert_ns_ = now_ns;
  if (alert != StreamAlert::kShutdown) alerts_sent_.fetch_add(1, std::memory_order_relaxed);
}

void Pipeline::output_loop() {
  PoseItem item;
  for (;;) {
    output_turn_ns_.store(monotonic_ns(), std::memory_order_relaxed);
    if (poses_.pop(item)) {
      if (item.end) break;
      last_frame_index_ = item.pose.frame_index;
      last_capture_ns_ = item.pose.capture_ns;
      publish(item.pose);
      latency_.record(item.pose.publish_ns - item.start_ns);
      poses_published_.fetch_add(1, std::memory_order_release);
      if (lockstep_) space_signal_.notify();
      state_.store(item.pose.state, std::memory_order_relaxed);
      last_result_ns_ = item.pose.publish_ns;
    } else {
      poses_signal_.wait(kPollMs);
    }
    const std::uint64_t now = monotonic_ns();
    if (camera_alert_.exchange(false, std::memory_order_acq_rel)) {
      send_alert(StreamAlert::kCameraLost, now);
    } else {
      // No result for too long (health_rules.hpp): tracking stalled or camera lost.
      const StreamAlert alert = stall_alert(now, last_result_ns_, last_alert_ns_,
                                            last_arrival_ns_.load(std::memory_order_acquire), stall_ns_);
      if (alert != StreamAlert::kNone) send_alert(alert, now);
    }
  }
  send_alert(StreamAlert::kShutdown, monotonic_ns());
  finished_flag_.store(true, std::memory_order_release);
  finished_.notify();
}

bool Pipeline::alive() const {
  // An idle thread turns every kPollMs, so that much comes on top of the stall timeout.
  const std::uint64_t limit = stall_ns_ + static_cast<std::uint64_t>(kPollMs) * 1000000ull;
  const std::uint64_t now = monotonic_ns();
  return turned_within(tracking_turn_ns_.load(std::memory_order_relaxed), now, limit) &&
         turned_within(output_turn_ns_.load(std::memory_order_relaxed), now, limit);
}

PipelineSnapshot Pipeline::snapshot() const {
  PipelineSnapshot s;
  s.frames_captured = frames_captured_.load(std::memory_order_relaxed);
  s.frames_dropped = frames_dropped_.load(std::memory_order_relaxed);
  s.frames_tracked = frames_tracked_.load(std::memory_order_relaxed);
  s.incomplete_sets = incomplete_sets_.load(std::memory_order_relaxed);
  s.frozen_images = frozen_images_.load(std::memory_order_relaxed);
  s.skewed_images = skewed_images_.load(std::memory_order_relaxed);
  s.unstructured_images = unstructured_images_.load(std::memory_order_relaxed);
  s.source_dropped = source_dropped_.load(std::memory_order_relaxed);
  s.stamps_ahead = stamps_ahead_.load(std::memory_order_relaxed);
  s.capture_errors = capture_errors_.load(std::memory_order_relaxed);
  s.poses_published = poses_published_.load(std::memory_order_relaxed);
  s.alerts_sent = alerts_sent_.load(std::memory_order_relaxed);
  s.pose_ring_drops = pose_ring_drops_.load(std::memory_order_relaxed);
  s.send_failures = send_failures_.load(std::memory_order_relaxed);
  s.sequence = sequence_.load(std::memory_order_relaxed);
  s.state = state_.load(std::memory_order_relaxed);
  s.latency = latency_.summary();
  return s;
}

void Pipeline::format_status(char* out, std::size_t size) const {
  const PipelineSnapshot s = snapshot();
  static const char* const kStates[] = {"tracking", "degraded", "lost"};
  // Two calls: glibc formats more than a dozen conversions on a heap buffer (printf_positional,
  // seen by the sanitizer build's heap counter), and this runs in the steady state.
  const int n = std::snprintf(out, size,
                              "frames=%" PRIu64 " tracked=%" PRIu64 " drops=%" PRIu64 " source_drops=%" PRIu64
                              " incomplete=%" PRIu64 " frozen=%" PRIu64 " skewed=%" PRIu64 " unstructured=%" PRIu64,
                              s.frames_captured, s.frames_tracked, s.frames_dropped + s.pose_ring_drops,
                              s.source_dropped, s.incomplete_sets, s.frozen_images, s.skewed_images,
                              s.unstructured_images);
  if (n < 0 || static_cast<std::size_t>(n) >= size) return;
  std::snprintf(out + n, size - static_cast<std::size_t>(n),
                " state=%s published=%" PRIu64 " alerts=%" PRIu64 " send_failures=%" PRIu64
                " latency_ms p50=%.2f p99=%.2f max=%.2f stamps_ahead=%" PRIu64,
                kStates[s.state > 2 ? 2 : s.state], s.poses_published, s.alerts_sent, s.send_failures,
                s.latency.median_ms, s.latency.p99_ms, s.latency.max_ms, s.stamps_ahead);
}

}  // namespace daemon
}  // namespace moccd
