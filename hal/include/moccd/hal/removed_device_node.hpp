// Whether this process still holds open a file that has since been removed, among the paths that
// start with one of the given prefixes ("/dev/video"): the sign of a device unplugged under a
// library that was not told of it (libcamera without udev's hotplug events keeps its descriptors
// of the gone device nodes). Reads /proc/self/fd; for teardown decisions, not the steady state.
#pragma once

namespace moccd {
namespace hal {

bool holds_removed_file(const char* const* prefixes, int prefix_count);

}  // namespace hal
}  // namespace moccd
