// The V4L2 backend against three vivid devices: formats, timestamps, pairing, drop detection,
// an unplug and a fatal streaming error, each camera's recovery. Prints one result line.
#pragma once

namespace moccd {
namespace tools {

struct V4l2CheckOptions {
  const char* devices[3] = {"/dev/video0", "/dev/video1", "/dev/video2"};
  bool expect_multiplanar = false;
  const char* label = "v4l2";
  int sets = 30;
};

// 0 when every check passed.
int run_v4l2_check(const V4l2CheckOptions& options);

}  // namespace tools
}  // namespace moccd
