// Decides which cameras' oldest waiting frames form one frame set. Pure logic on timestamps and
// sequence numbers, shared by the streaming backends and tested on its own.
//
// The oldest waiting frame of all cameras is the anchor. Its partners are the other cameras'
// oldest frames taken at the same instant: within the tolerance of the anchor's timestamp
// (kTimestamp), or with the anchor's sequence number and a timestamp within the tolerance
// (kSequence, for hardware-triggered sensors). A camera whose oldest frame is later than that lost
// the anchor's instant, so the set can be closed once every camera that is expected to deliver
// has a frame waiting, once a camera's queue is full, or once the anchor has waited longer than the
// partner timeout. A closed group with fewer frames than the minimum is discarded as unpaired.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"

namespace moccd {
namespace hal {

enum class PairingMode { kTimestamp, kSequence };

struct PairingRules {
  PairingMode mode = PairingMode::kTimestamp;
  std::uint64_t tolerance_ns = 0;
  std::uint64_t partner_timeout_ns = 0;  // longest wait of the anchor for missing partners
  int min_cameras = 1;                   // smaller groups are discarded as unpaired
};

// The rules a streaming backend pairs by: the configured values, each 0 replaced by its default
// for `camera_count` cameras at `frame_interval_ns`: the tolerance of pairing_tolerance_for()
// (capture.hpp: half a frame interval), a partner timeout of two frame intervals, and sets of at
// least two cameras in a rig of two or more (else one).
PairingRules pairing_rules_with_defaults(PairingMode mode, std::uint64_t tolerance_ns,
                                         std::uint64_t partner_timeout_ns, int min_cameras,
                                         int camera_count, std::uint64_t frame_interval_ns);

// The oldest waiting frame of one camera.
struct PairingHead {
  bool expected = false;   // the camera is streaming and should deliver: wait for it
  bool has_frame = false;  // a frame is waiting
  bool queue_full = false; // the camera cannot hold another frame: decide now
  std::uint64_t timestamp_ns = 0;
  std::uint32_t sequence = 0;
  std::uint64_t arrival_ns = 0;  // when the backend dequeued it (monotonic)
};

struct PairingDecision {
  enum Kind { kWait, kDeliver, kDiscard } kind = kWait;
  unsigned camera_mask = 0;   // the cameras of the group (kDeliver, kDiscard)
  int anchor = -1;            // camera holding the anchor frame
  std::uint64_t wait_until_ns = 0;  // kWait with a frame waiting: when the anchor's wait ends
};

PairingDecision decide_pairing(const PairingHead heads[], int camera_count,
                               const PairingRules& rules, std::uint64_t now_ns);

}  // namespace hal
}  // namespace moccd
