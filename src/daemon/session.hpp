// The session number of the pose stream (docs/pose-stream.md): CLOCK_REALTIME in nanoseconds at
// start, and with a state file also above every session that file has recorded, so it increases
// across restarts even when the clock went back. Init only.
#pragma once

#include <cstdint>

#include "moccd/status.hpp"

namespace moccd {
namespace daemon {

// state_file may be null or empty: the clock alone.
Status next_session(const char* state_file, std::uint64_t& session, Message& error);

}  // namespace daemon
}  // namespace moccd
