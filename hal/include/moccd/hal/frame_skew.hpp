// Which cameras of a frame set were exposed at (nearly) the same time. The tracker fuses a set's
// images as one instant; a camera stamped apart from the others by more than the tolerance saw the
// limb somewhere else, and fusing it would pull the fit between two poses while the state claims
// full confidence. Such a camera is left out of the set like a missing one (the state degrades);
// the rest keep the pose valid. The camera screen's tolerance follows the capture source's pairing
// tolerance unless configured (camera_screen.hpp).
#pragma once

#include <cstdint>

#include "moccd/hal/capture.hpp"

namespace moccd {
namespace hal {

struct SimultaneousCameras {
  std::uint32_t mask = 0;          // present cameras within the tolerance of each other
  std::uint64_t timestamp_ns = 0;  // the earliest timestamp among them (0: none present)
};

// The largest group of present cameras whose timestamps lie within `max_skew_ns` of each other
// (a window starting at one camera's timestamp); of equal groups, the earliest. A set within the
// tolerance keeps every present camera.
SimultaneousCameras simultaneous_cameras(const FrameSet& set, std::uint64_t max_skew_ns);

}  // namespace hal
}  // namespace moccd
