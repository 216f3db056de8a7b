// The file HAL: replays a sequence folder (docs: dataset-format.md) through the capture interface
// exactly as the cameras would deliver it: synchronized frame sets borrowed from a pool allocated in
// start(), per-camera timestamps, gaps where an image is missing or broken, and on request the
// faults of a FaultPlan. After start() nothing allocates, errors included.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "fault_plan.hpp"
#include "moccd/hal/capture.hpp"
#include "moccd/hal/frame_pool.hpp"
#include "moccd/io/sequence.hpp"
#include "moccd/rig.hpp"

namespace moccd {
namespace hal {

enum class PlaybackMode {
  kAsFastAsPossible,  // the next set is ready at once
  kRecordedRate,      // sets are paced by their timestamps on CLOCK_MONOTONIC
};

struct FileCaptureConfig {
  std::string sequence_dir;
  unsigned camera_mask = 0xFFu;  // bit c set: camera c is read; the others are never present
  PlaybackMode playback = PlaybackMode::kAsFastAsPossible;
  bool loop = false;             // start again at frame 0 after the last frame (soak tests)
  std::uint64_t passes = 0;      // with loop: end after this many passes (0: loop for ever)
  FaultPlan faults;
};

class FileCapture final : public CaptureSource {
 public:
  // Reads sequence.yaml and rig.yaml (init time); init_status() tells whether that worked.
  explicit FileCapture(const FileCaptureConfig& config);

  Status init_status() const { return init_status_; }
  const SequenceInfo& sequence() const { return info_; }
  const Rig& rig() const { return rig_; }

  int camera_count() const override;
  // Checks the camera folders, reads timestamps.csv and allocates the pool.
  Status start() override;
  // Delivers frame sets in file order. A camera whose image is missing, unreadable or of the wrong
  // size is delivered as not present and last_error() names the file; the set still arrives.
  Status acquire(const FrameSet** frames, int timeout_ms) override;
  void release(const FrameSet* frames) override;
  void stop() override;
  const Message& last_error() const override { return error_; }
  CaptureStats stats() const override { return stats_; }
  // Half the sequence's frame interval (sequence.yaml's fps), as a timestamp pairing of the
  // recording rig would have paired its frames by default; 0 before a sequence was read.
  std::uint64_t pairing_tolerance_ns() const override;

 private:
  bool enabled(int camera) const { return (config_.camera_mask >> camera) & 1u; }
  bool fault(FaultKind kind, std::uint64_t running_frame, int camera, int* event = nullptr) const;
  Status load_timestamps(std::string& error);
  std::int64_t recorded_timestamp(int frame, int camera) const;
  std::uint64_t set_time_ns(int frame) const;
  void fill_camera(FrameSet* set, int frame, std::uint64_t running_frame, int camera);
  void corrupt(ImageBuffer& image, FaultKind kind, std::uint64_t running_frame, int camera) const;
  Status wait_until(std::uint64_t deadline_ns, int timeout_ms);

  FileCaptureConfig config_;
  Status init_status_ = Status::kOk;
  SequenceInfo info_;
  Rig rig_;
  FramePool pool_;
  Message error_;
  CaptureStats stats_;

  // The folder leaves room in path_ for "/camN/NNNNNN.pgm" with any camera and frame number.
  static constexpr int kDirLength = capacity::kMaxPathLength - 40;
  char dir_[kDirLength] = {};
  char path_[capacity::kMaxPathLength] = {};
  // Recorded capture times from timestamps.csv, frames x cameras; kNoTimestamp where absent.
  std::unique_ptr<std::int64_t[]> timestamps_;
  bool have_timestamp_file_ = false;
  std::int64_t loop_period_ns_ = 0;  // added to every timestamp once per completed loop

  bool started_ = false;
  int next_frame_ = 0;
  std::uint64_t loop_ = 0;
  std::uint64_t running_frame_ = 0;
  std::uint32_t dropped_since_[capacity::kMaxCameras] = {};
  bool clock_started_ = false;
  std::uint64_t wall_start_ns_ = 0;
  std::uint64_t stream_start_ns_ = 0;
  bool pending_ = false;
  std::uint64_t ready_at_ns_ = 0;
};

}  // namespace hal
}  // namespace moccd
