#include "file_capture.hpp"

#include <sys/stat.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>

#include "pgm_reader.hpp"

namespace moccd {
namespace hal {
namespace {

constexpr std::int64_t kNoTimestamp = std::numeric_limits<std::int64_t>::min();

std::uint64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL +
         static_cast<std::uint64_t>(ts.tv_nsec);
}

void sleep_until_ns(std::uint64_t deadline_ns) {
  timespec ts;
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1000000000ULL);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1000000000ULL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

bool is_directory(const char* path) {
  struct stat st;
  return ::stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

FileCapture::FileCapture(const FileCaptureConfig& config) : config_(config) {
  std::string error;
  if (config.sequence_dir.size() + 1 >= sizeof dir_) {
    error_.set("%.200s...: sequence path longer than %d characters", config.sequence_dir.c_str(),
               kDirLength - 1);
    init_status_ = Status::kInvalidArgument;
    return;
  }
  init_status_ = load_sequence(config.sequence_dir, info_, rig_, error);
  if (!ok(init_status_)) {
    error_.set("%s", error.c_str());
    return;
  }
  std::snprintf(dir_, sizeof dir_, "%s", info_.dir.c_str());
}

int FileCapture::camera_count() const { return ok(init_status_) ? rig_.camera_count : 0; }

Status FileCapture::start() {
  if (!ok(init_status_)) return init_status_;
  stop();
  for (int c = 0; c < rig_.camera_count; ++c) {
    if (!enabled(c)) continue;
    std::snprintf(path_, sizeof path_, "%s/cam%d", dir_, c);
    if (!is_directory(path_)) {
      error_.set("%s: camera folder missing (rig.yaml lists %d cameras)", path_,
                 rig_.camera_count);
      return Status::kMissing;
    }
  }
  std::string error;
  Status s = load_timestamps(error);
  if (!ok(s)) {
    error_.set("%s", error.c_str());
    return s;
  }
  int widths[capacity::kMaxCameras];
  int heights[capacity::kMaxCameras];
  for (int c = 0; c < rig_.camera_count; ++c) {
    widths[c] = rig_.cameras[c].intrinsics().width;
    heights[c] = rig_.cameras[c].intrinsics().height;
  }
  s = pool_.allocate(rig_.camera_count, widths, heights, error_);
  if (!ok(s)) return s;
  stats_ = CaptureStats{};
  next_frame_ = 0;
  loop_ = 0;
  running_frame_ = 0;
  for (std::uint32_t& d : dropped_since_) d = 0;
  clock_started_ = false;
  pending_ = false;
  started_ = true;
  return Status::kOk;
}

std::uint64_t FileCapture::pairing_tolerance_ns() const {
  if (!ok(init_status_) || !(info_.fps > 0)) return 0;
  return pairing_tolerance_for(0, static_cast<std::uint64_t>(std::llround(1e9 / info_.fps)));
}

Status FileCapture::load_timestamps(std::string& error) {
  const int cameras = rig_.camera_count;
  const std::size_t entries = static_cast<std::size_t>(info_.frames) * cameras;
  const double period_ns = 1e9 / info_.fps;
  have_timestamp_file_ = false;
  timestamps_.reset();
  loop_period_ns_ = std::llround(info_.frames * period_ns);

  const std::string path = sequence_file(info_.dir, "timestamps.csv");
  std::ifstream in(path);
  if (!in) return Status::kOk;  // optional: frame / fps then
  timestamps_.reset(new std::int64_t[entries]);
  for (std::size_t i = 0; i < entries; ++i) timestamps_[i] = kNoTimestamp;
  std::string line;
  int line_number = 0;
  std::int64_t lowest = std::numeric_limits<std::int64_t>::max();
  std::int64_t highest = std::numeric_limits<std::int64_t>::min();
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      if (line != "frame,camera,t_ns") {
        error = path + ":1: header must be 'frame,camera,t_ns'";
        return Status::kFormatError;
      }
      continue;
    }
    if (line.empty()) continue;
    if (static_cast<std::size_t>(line_number) > 2 * entries + 16) {
      error = path + ": more rows than frames x cameras";
      return Status::kFormatError;
    }
    long long frame = 0, camera = 0, t_ns = 0;
    char tail = 0;
    if (std::sscanf(line.c_str(), "%lld,%lld,%lld%c", &frame, &camera, &t_ns, &tail) != 3) {
      error = path + ":" + std::to_string(line_number) + ": expected 'frame,camera,t_ns' integers";
      return Status::kFormatError;
    }
    if (frame < 0 || frame >= info_.frames || camera < 0 || camera >= cameras || t_ns < 0) {
      error = path + ":" + std::to_string(line_number) + ": frame " + std::to_string(frame) +
              " camera " + std::to_string(camera) + " is outside the sequence (" +
              std::to_string(info_.frames) + " frames, " + std::to_string(cameras) +
              " cameras) or the time is negative";
      return Status::kFormatError;
    }
    std::int64_t& slot = timestamps_[static_cast<std::size_t>(frame) * cameras + camera];
    if (slot != kNoTimestamp) {
      error = path + ":" + std::to_string(line_number) + ": second entry for frame " +
              std::to_string(frame) + " camera " + std::to_string(camera);
      return Status::kFormatError;
    }
    slot = t_ns;
    lowest = std::min<std::int64_t>(lowest, t_ns);
    highest = std::max<std::int64_t>(highest, t_ns);
  }
  have_timestamp_file_ = true;
  if (highest >= lowest) loop_period_ns_ = highest - lowest + std::llround(period_ns);
  return Status::kOk;
}

std::int64_t FileCapture::recorded_timestamp(int frame, int camera) const {
  if (!have_timestamp_file_) return std::llround(frame * 1e9 / info_.fps);
  return timestamps_[static_cast<std::size_t>(frame) * rig_.camera_count + camera];
}

std::uint64_t FileCapture::set_time_ns(int frame) const {
  std::int64_t earliest = std::numeric_limits<std::int64_t>::max();
  for (int c = 0; c < rig_.camera_count; ++c) {
    const std::int64_t t = recorded_timestamp(frame, c);
    if (t != kNoTimestamp && t < earliest) earliest = t;
  }
  if (earliest == std::numeric_limits<std::int64_t>::max()) {
    earliest = std::llround(frame * 1e9 / info_.fps);
  }
  return static_cast<std::uint64_t>(earliest + static_cast<std::int64_t>(loop_) * loop_period_ns_);
}

bool FileCapture::fault(FaultKind kind, std::uint64_t running_frame, int camera,
                        int* event) const {
  const FaultPlan& plan = config_.faults;
  for (int i = 0; i < plan.count; ++i) {
    if (plan.events[i].kind == kind && plan.fires(i, running_frame, camera)) {
      if (event != nullptr) *event = i;
      return true;
    }
  }
  return false;
}

Status FileCapture::wait_until(std::uint64_t deadline_ns, int timeout_ms) {
  const std::uint64_t now = monotonic_ns();
  if (now >= deadline_ns) return Status::kOk;
  const std::uint64_t limit = now + static_cast<std::uint64_t>(timeout_ms < 0 ? 0 : timeout_ms) *
                                        1000000ULL;
  if (deadline_ns > limit) {
    sleep_until_ns(limit);
    return Status::kTimeout;
  }
  sleep_until_ns(deadline_ns);
  return Status::kOk;
}

Status FileCapture::acquire(const FrameSet** frames, int timeout_ms) {
  *frames = nullptr;
  if (!started_) {
    error_.set("%s: acquire() before a successful start()", dir_);
    return Status::kInvalidArgument;
  }
  if (next_frame_ >= info_.frames) {
    if (!config_.loop || (config_.passes > 0 && loop_ + 1 >= config_.passes)) return Status::kEndOfStream;
    next_frame_ = 0;
    ++loop_;
  }
  const int frame = next_frame_;
  const std::uint64_t set_time = set_time_ns(frame);

  if (!pending_) {
    // When the set becomes available: now, or paced by the recorded clock; plus injected delay.
    const std::uint64_t now = monotonic_ns();
    if (!clock_started_) {
      clock_started_ = true;
      wall_start_ns_ = now;
      stream_start_ns_ = set_time;
    }
    ready_at_ns_ = config_.playback == PlaybackMode::kRecordedRate
                       ? wall_start_ns_ + (set_time - stream_start_ns_)
                       : now;
    int event = -1;
    if (fault(FaultKind::kDelay, running_frame_, -1, &event)) {
      ready_at_ns_ += static_cast<std::uint64_t>(config_.faults.events[event].value) * 1000ULL;
    }
    pending_ = true;
  }
  const Status waited = wait_until(ready_at_ns_, timeout_ms);
  if (!ok(waited)) return waited;

  FrameSet* set = pool_.borrow();
  if (set == nullptr) {
    error_.set("%s: every frame set of the pool is borrowed; release() them", dir_);
    return Status::kInvalidArgument;
  }
  pending_ = false;
  set->frame_index = static_cast<std::uint64_t>(frame);
  set->camera_count = rig_.camera_count;
  for (int c = 0; c < rig_.camera_count; ++c) fill_camera(set, frame, running_frame_, c);

  std::uint64_t earliest = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t latest = 0;
  int present = 0, wanted = 0;
  for (int c = 0; c < rig_.camera_count; ++c) {
    wanted += enabled(c) ? 1 : 0;
    if (!set->cameras[c].present) continue;
    ++present;
    earliest = std::min(earliest, set->cameras[c].timestamp_ns);
    latest = std::max(latest, set->cameras[c].timestamp_ns);
  }
  set->timestamp_ns = present > 0 ? earliest : set_time;
  set->skew_ns = present > 0 ? static_cast<std::int64_t>(latest - earliest) : 0;
  ++stats_.sets_delivered;
  if (present < wanted) ++stats_.incomplete_sets;
  ++next_frame_;
  ++running_frame_;
  *frames = set;
  return Status::kOk;
}

void FileCapture::fill_camera(FrameSet* set, int frame, std::uint64_t running_frame, int camera) {
  CameraFrame& out = set->cameras[camera];
  out.present = false;
  out.timestamp_ns = 0;
  out.dropped_before = 0;
  out.sequence = static_cast<std::uint32_t>(running_frame);
  if (!enabled(camera) || fault(FaultKind::kMissing, running_frame, camera)) return;
  if (fault(FaultKind::kDrop, running_frame, camera)) {
    ++dropped_since_[camera];
    ++stats_.frames_dropped;
    return;
  }
  int freeze = -1;
  int source_frame = frame;
  if (fault(FaultKind::kFreeze, running_frame, camera, &freeze)) {
    const int first = config_.faults.events[freeze].first_frame;
    source_frame = first >= 0 ? first % info_.frames : 0;
  }
  const std::int64_t recorded = recorded_timestamp(frame, camera);
  if (recorded == kNoTimestamp) {
    error_.set("%s/timestamps.csv: no entry for frame %d camera %d", dir_, frame, camera);
    ++stats_.errors;
    ++dropped_since_[camera];
    return;
  }
  frame_image_path(dir_, camera, source_frame, path_, sizeof path_);
  ImageBuffer buffer = pool_.buffer(set, camera);
  if (!ok(read_pgm(path_, buffer, error_))) {
    ++stats_.errors;
    ++dropped_since_[camera];
    return;
  }
  out.image.max_value = buffer.max_value;
  static const FaultKind kCorruptions[] = {FaultKind::kBlack, FaultKind::kSaturated,
                                           FaultKind::kNoise, FaultKind::kStripes};
  for (FaultKind kind : kCorruptions) {
    if (fault(kind, running_frame, camera)) corrupt(buffer, kind, running_frame, camera);
  }
  std::int64_t t = recorded + static_cast<std::int64_t>(loop_) * loop_period_ns_;
  for (int i = 0; i < config_.faults.count; ++i) {
    if (config_.faults.events[i].kind == FaultKind::kTimestampOffset &&
        config_.faults.fires(i, running_frame, camera)) {
      t += config_.faults.events[i].value;
    }
  }
  out.timestamp_ns = static_cast<std::uint64_t>(t < 0 ? 0 : t);
  out.dropped_before = dropped_since_[camera];
  dropped_since_[camera] = 0;
  out.present = true;
}

void FileCapture::corrupt(ImageBuffer& image, FaultKind kind, std::uint64_t running_frame,
                          int camera) const {
  const std::uint16_t full = image.max_value;
  std::uint64_t state =
      static_cast<std::uint64_t>(config_.faults.uniform(0x5eed, running_frame, camera) * 9.0e15);
  for (int y = 0; y < image.height; ++y) {
    std::uint16_t* row = image.pixels + static_cast<std::size_t>(y) * image.stride;
    for (int x = 0; x < image.width; ++x) {
      switch (kind) {
        case FaultKind::kBlack: row[x] = 0; break;
        case FaultKind::kSaturated: row[x] = full; break;
        case FaultKind::kNoise:
          row[x] = static_cast<std::uint16_t>(splitmix64(state) % (static_cast<std::uint64_t>(full) + 1));
          break;
        case FaultKind::kStripes:
          if ((y / 16) % 2 == 1) row[x] = full;
          break;
        default: break;
      }
    }
  }
}

void FileCapture::release(const FrameSet* frames) { pool_.give_back(frames); }

void FileCapture::stop() {
  started_ = false;
  pending_ = false;
}

}  // namespace hal
}  // namespace moccd
