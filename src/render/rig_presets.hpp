// Camera rigs the renderer can simulate. The default is a trinocular L-shaped grey-scale VGA head
// like the paper's Digiclops: a reference camera, one 10 cm to its right and one 10 cm above it,
// roughly parallel optical axes, real-lens radial-tangential distortion, and small differences in
// focal length, principal point, orientation, gain and offset between the cameras.
#pragma once

#include <string>

#include "moccd/rig.hpp"
#include "render/random.hpp"

namespace moccd {
namespace render {

// Radiometry of one camera's sensor (not part of the calibration file).
struct SensorResponse {
  double gain = 1.0;        // multiplies the exposure
  double offset = 0.0;      // black level in output units (8-bit scale)
  double vignetting = 0.0;  // relative loss at the image corner
};

struct RigPreset {
  Rig rig;
  SensorResponse response[capacity::kMaxCameras];
};

// Names: "digiclops" (default: 3 cameras, L-shaped, 10 cm), "stereo" (cameras 0 and 1 of it),
// "mono" (camera 0), "wide" (3 cameras, 25 cm L, converging by 3 degrees), "pinhole" (the
// digiclops geometry without distortion). The variations are drawn from the seed. `scale` shrinks
// the sensor (0.5: 320x240 with half the focal length, the same field of view), for fast tests.
bool make_rig(const std::string& name, std::uint64_t seed, RigPreset* preset, std::string& error,
              double scale = 1.0);

}  // namespace render
}  // namespace moccd
