#include "device_controls.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstring>

namespace moccd {
namespace tools {

DeviceControls::DeviceControls(const char* device) { fd_ = ::open(device, O_RDWR | O_NONBLOCK); }

DeviceControls::~DeviceControls() { close(); }

void DeviceControls::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool DeviceControls::set(const char* name, std::int32_t value) {
  if (fd_ < 0) return false;
  v4l2_queryctrl query{};
  query.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  while (::ioctl(fd_, VIDIOC_QUERYCTRL, &query) == 0) {
    if (std::strcmp(reinterpret_cast<const char*>(query.name), name) == 0) {
      v4l2_control control{};
      control.id = query.id;
      control.value = value;
      return ::ioctl(fd_, VIDIOC_S_CTRL, &control) == 0;
    }
    query.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  return false;
}

}  // namespace tools
}  // namespace moccd
