// Faults the file HAL injects on request, so the tracker's handling of real camera trouble can be
// tested on a replay: dropped frames, a missing camera, corrupt images, a frozen camera, wrong or
// out-of-order timestamps, late frames. Every decision is a pure function of the seed, the event,
// the running frame number and the camera, so a fault run is exactly repeatable.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"

namespace moccd {
namespace hal {

enum class FaultKind {
  kDrop,             // the frame is lost on the way (counted in dropped_before and stats)
  kMissing,          // the camera delivers nothing (unplugged, powered down)
  kBlack,            // the image is all 0
  kSaturated,        // the image is all max_value
  kNoise,            // the image is uniform noise over 0..max_value
  kStripes,          // every other band of 16 rows is saturated (a readout fault)
  kFreeze,           // the camera repeats the image of the event's first frame
  kTimestampOffset,  // `value` ns are added to the timestamp; beyond one period: out of order
  kDelay,            // the set arrives `value` microseconds late (camera is ignored)
};

struct FaultEvent {
  FaultKind kind = FaultKind::kDrop;
  int camera = -1;          // the camera it hits; -1: every camera
  int first_frame = 0;      // running frame number (counts on across loops)
  int last_frame = -1;      // inclusive; -1: to the end of the replay (forever)
  double probability = 1.0;  // chance per frame and camera inside the range
  std::int64_t value = 0;   // kTimestampOffset: nanoseconds; kDelay: microseconds
};

struct FaultPlan {
  std::uint64_t seed = 1;
  int count = 0;
  FaultEvent events[capacity::kMaxFaultEvents];

  // False when the plan is full.
  bool add(const FaultEvent& event) {
    if (count >= capacity::kMaxFaultEvents) return false;
    events[count++] = event;
    return true;
  }

  // Whether event `index` hits `camera` at running frame `frame`.
  bool fires(int index, std::uint64_t frame, int camera) const;

  // A deterministic uniform number in [0, 1) for (salt, frame, camera).
  double uniform(std::uint64_t salt, std::uint64_t frame, int camera) const;
};

// A small fast generator for noise images (splitmix64).
std::uint64_t splitmix64(std::uint64_t& state);

}  // namespace hal
}  // namespace moccd
