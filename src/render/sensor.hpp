// From scene radiance to the numbers a camera delivers: lens blur (the optics' point spread plus
// defocus of the background), vignetting, photo-response non-uniformity, the camera's gain and
// black level, shot noise and read noise, quantisation.
#pragma once

#include <cstdint>
#include <vector>

#include "render/raycaster.hpp"
#include "render/rig_presets.hpp"

namespace moccd {
namespace render {

struct SensorModel {
  double psf_sigma = 0.65;         // pixels: the lens's point spread at the focus distance
  double exposure = 235.0;         // output units (8-bit scale) for radiance 1
  double electrons_per_unit = 55;  // conversion gain: shot noise variance = signal / this
  double read_noise = 1.3;         // output units (8-bit scale)
  double prnu = 0.006;             // pixel-to-pixel gain spread
};

// Separable Gaussian blur of the rows [y0, y1) (whole image when y0 = y1 = 0).
void gaussian_blur(Image& image, double sigma);
// Blurs only the rectangle `box` (reading outside it as needed).
void gaussian_blur_box(const Image& source, Image& target, double sigma, const PixelBox& box);

// Per-camera static response: vignetting and PRNU (from the seed).
Image flat_field(int width, int height, const SensorResponse& response, const SensorModel& model,
                 std::uint64_t seed);

// Final samples with full scale `max_value` (255 for 8-bit, 4095 for 12-bit, ...): noise drawn
// from `seed` so that each (sequence, frame, camera) has its own, repeatable, noise.
void expose(const Image& radiance, const Image& flat, const SensorResponse& response,
            const SensorModel& model, int max_value, std::uint64_t seed, std::vector<std::uint16_t>& out);

}  // namespace render
}  // namespace moccd
