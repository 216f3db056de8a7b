// The capture interface every backend implements: the file HAL (replay), V4L2 and libcamera.
// A source delivers synchronized frame sets borrowed from a pool it allocated in start(); the
// caller returns each set with release(). After start() no call allocates.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/image.hpp"
#include "moccd/status.hpp"

namespace moccd {
namespace hal {

// One camera's contribution to a frame set.
struct CameraFrame {
  bool present = false;              // false: this camera delivered nothing usable for this set
  ImageView image;                   // valid while the set is borrowed
  std::uint64_t timestamp_ns = 0;    // CLOCK_MONOTONIC; start of exposure where the source knows it
  std::uint32_t sequence = 0;        // the camera's own frame counter
  std::uint32_t dropped_before = 0;  // frames this camera lost since its previous delivered frame
};

// Up to kMaxCameras images taken at (nearly) the same time.
struct FrameSet {
  std::uint64_t frame_index = 0;   // running frame number (a replay: the file's frame number)
  std::uint64_t timestamp_ns = 0;  // capture time of the set: earliest present camera
  std::int64_t skew_ns = 0;        // latest minus earliest timestamp of the present cameras
  int camera_count = 0;            // cameras of the rig, present or not
  CameraFrame cameras[capacity::kMaxCameras];

  int present_count() const {
    int n = 0;
    for (int c = 0; c < camera_count; ++c) n += cameras[c].present ? 1 : 0;
    return n;
  }
};

// Counters a source keeps from start(); a daemon reports them.
struct CaptureStats {
  std::uint64_t sets_delivered = 0;
  std::uint64_t incomplete_sets = 0;  // sets delivered with at least one camera missing
  std::uint64_t frames_dropped = 0;   // frames lost before pairing (sequence gaps, pool full)
  std::uint64_t unpaired_frames = 0;  // frames discarded because no partner arrived in tolerance
  std::uint64_t errors = 0;           // device or file errors reported through last_error()
};

// The timestamp pairing tolerance of a source running at `frame_interval_ns`: the configured one,
// or (0 configured) half a frame interval, the widest that still pairs each frame with its own
// instant (any wider, a camera's next frame can be nearer). The V4L2 and libcamera backends pair
// within it; the camera screen's default skew tolerance follows it (camera_screen.hpp).
inline std::uint64_t pairing_tolerance_for(std::uint64_t configured_ns, std::uint64_t frame_interval_ns) {
  return configured_ns != 0 ? configured_ns : frame_interval_ns / 2;
}

class CaptureSource {
 public:
  virtual ~CaptureSource() = default;

  // Cameras this source delivers, known after construction from its configuration.
  virtual int camera_count() const = 0;

  // Opens devices or files and allocates every buffer. The only call that may allocate.
  virtual Status start() = 0;

  // Borrows the next frame set, waiting at most timeout_ms. kEndOfStream ends a replay; kTimeout
  // means nothing arrived. A set with missing cameras is still delivered (check `present`). A
  // camera silent for the backend's own camera timeout is reported once as a kTimeout that counts
  // in stats().errors, with last_error() naming the camera; a plain wait counts no error.
  virtual Status acquire(const FrameSet** frames, int timeout_ms) = 0;

  // Returns a borrowed set to the pool. Every acquired set must be released exactly once.
  virtual void release(const FrameSet* frames) = 0;

  virtual void stop() = 0;

  // The reason behind the latest non-ok status, naming the file or device.
  virtual const Message& last_error() const = 0;

  virtual CaptureStats stats() const = 0;

  // How far apart the timestamps of one set's cameras may lie: the tolerance the source pairs
  // within (pairing_tolerance_for above), or for a source that does not pair (a replay) the one its
  // recording rate gives. 0 while not yet known (a streaming backend knows it after start()).
  virtual std::uint64_t pairing_tolerance_ns() const = 0;
};

}  // namespace hal
}  // namespace moccd
