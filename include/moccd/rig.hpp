// The calibrated cameras of the sensor head, in the order of rig.yaml (camera i reads folder
// cam<i>). Fixed storage: up to capacity::kMaxCameras cameras, names of up to 31 characters.
#pragma once

#include <cstring>

#include "moccd/camera.hpp"
#include "moccd/capacity.hpp"

namespace moccd {

inline constexpr int kMaxCameraNameLength = 31;  // characters, without the terminating zero

struct Rig {
  int camera_count = 0;
  Camera cameras[capacity::kMaxCameras];
  char names[capacity::kMaxCameras][kMaxCameraNameLength + 1] = {};

  // Index of the camera with this name, or -1.
  int find(const char* name) const {
    for (int i = 0; i < camera_count; ++i) {
      if (std::strcmp(names[i], name) == 0) return i;
    }
    return -1;
  }
};

}  // namespace moccd
