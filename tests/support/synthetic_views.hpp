// Test scenes for the MOCCD with known truth: a trinocular rig like the sensor head's and images
// of the model's own silhouette (limb grey over a background grey, antialiased, with noise). The
// benchmark renderer's scenes are harder; these isolate the estimator from model mismatch.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "moccd/contour.hpp"
#include "moccd/image.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/rig.hpp"

namespace moccd {
namespace test {

// L-shaped head: camera 0 at the world origin looking along +z, camera 1 10 cm to its right,
// camera 2 10 cm above it (y points down), VGA, f = 500 px, mild barrel distortion.
Rig make_test_rig(int cameras = 3);

PersonDimensions test_person();

// A forearm about 1.2 m in front of the head, pointing right and slightly away, hand bent.
Phi test_phi();

struct ViewStyle {
  double background = 80;   // grey levels of 255
  double limb = 170;
  double noise_sigma = 3;   // grey levels
  // Optional: a sinusoidal background texture of this amplitude and period (px) to add clutter.
  double texture_amplitude = 0;
  double texture_period = 23;
  std::uint32_t seed = 1;
};

// Images (8-bit data in 16-bit samples, max_value 255) of the closed silhouette of `phi`.
struct SyntheticViews {
  int camera_count = 0;
  std::vector<std::uint16_t> pixels[capacity::kMaxCameras];
  ImageView views[capacity::kMaxCameras];
};
void render_silhouettes(const Rig& rig, const PersonDimensions& person, const Phi& phi,
                        const ViewStyle& style, SyntheticViews& out);

// p1, p2, p3 distances (metres) between two parameter vectors.
struct PointErrors {
  double p1, p2, p3;
  double max() const { return p1 > p2 ? (p1 > p3 ? p1 : p3) : (p2 > p3 ? p2 : p3); }
};
PointErrors point_errors(const Phi& a, const Phi& b, const PersonDimensions& person);

// A prior covariance a tracker would use: 3 cm on p1, 0.1 rad on angles, 5 mm on radii.
PhiCov test_prior_cov();

}  // namespace test
}  // namespace moccd
