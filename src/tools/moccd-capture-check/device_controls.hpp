// Sets V4L2 controls by name on a second file handle, the way a test drives vivid's error
// injection ("Disconnect", "Percentage of Dropped Buffers") while the backend streams.
#pragma once

#include <cstdint>

namespace moccd {
namespace tools {

class DeviceControls {
 public:
  explicit DeviceControls(const char* device);
  ~DeviceControls();
  DeviceControls(const DeviceControls&) = delete;
  DeviceControls& operator=(const DeviceControls&) = delete;

  bool is_open() const { return fd_ >= 0; }
  // False when the device has no control of that name or refuses the value.
  bool set(const char* name, std::int32_t value);
  // Closing matters: vivid reconnects a "disconnected" device only once every handle is closed.
  void close();

 private:
  int fd_ = -1;
};

}  // namespace tools
}  // namespace moccd
