// What the tracker says about a frame, in the pose stream's terms (docs/pose-stream.md).
#pragma once

#include "moccd/pose_stream.hpp"
#include "moccd/track_output.hpp"

namespace moccd {
namespace daemon {

// Fills every field but session, sequence and publish_ns, which the output thread sets.
void to_datagram(const TrackOutput& out, PoseDatagram& pose);

}  // namespace daemon
}  // namespace moccd
