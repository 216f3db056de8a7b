// The libcamera backend against the cameras libcamera finds (vimc in the VM test): the stream it
// configures, SensorTimestamp ordering, sequences and images. Prints one result line.
#pragma once

namespace moccd {
namespace tools {

// 0 when every check passed. With `unplug` ("FILE=VALUE", e.g. a driver's sysfs unbind file), the
// value is written to the file after the sets and the camera's loss must be reported, naming it.
int run_libcamera_check(const char* label, int sets, const char* unplug = nullptr);

}  // namespace tools
}  // namespace moccd
