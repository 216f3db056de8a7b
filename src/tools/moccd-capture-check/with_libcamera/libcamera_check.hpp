// The libcamera backend against the cameras libcamera finds (vimc in the VM test): the stream it
// configures, SensorTimestamp ordering, sequences and images. Prints one result line.
#pragma once

namespace moccd {
namespace tools {

// 0 when every check passed.
int run_libcamera_check(const char* label, int sets);

}  // namespace tools
}  // namespace moccd
