// Image gradients at a fixed scale, as the edge-based reference methods use them (the MOCCD, in
// contrast, adapts its scale per sample point). Values are in share of full scale per pixel, so
// thresholds and energies mean the same for 8-, 10-, 12- and 16-bit images.
#pragma once

#include <cstdint>
#include <vector>

#include "moccd/image.hpp"
#include "moccd/types.hpp"

namespace moccd {
namespace reference {

struct GradientImage {
  int width = 0;
  int height = 0;
  std::vector<float> gx;         // d I / d x (sobel_gradient)
  std::vector<float> gy;         // d I / d y (sobel_gradient)
  std::vector<float> smoothed;   // G_sigma * I (smoothed_gradient_magnitude)
  std::vector<float> magnitude;  // |grad (G_sigma * I)| (smoothed_gradient_magnitude)

  bool empty() const { return width == 0 || height == 0; }
  void clear() { width = height = 0; }

  // Nearest pixel; 0 outside the image.
  float gx_at(int x, int y) const { return inside(x, y) ? gx[index(x, y)] : 0.0f; }
  float gy_at(int x, int y) const { return inside(x, y) ? gy[index(x, y)] : 0.0f; }
  // Bilinear interpolation of the magnitude; 0 outside the image (no edge there).
  Real magnitude_at(Real x, Real y) const;

  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }
};

// Sobel derivatives divided by 8: the derivative of a ramp of slope 1 is 1, a step of height h
// gives a peak of h / 2 over the two pixels beside it. Border pixels replicate the edge. An invalid
// view clears `out`.
void sobel_gradient(const ImageView& image, GradientImage& out);

// Magnitude of the gradient (central differences) of the image smoothed by a Gaussian of standard
// deviation sigma_px (separable, truncated at 3 sigma, replicated border). `scratch` is reused.
void smoothed_gradient_magnitude(const ImageView& image, Real sigma_px, std::vector<float>& scratch,
                                 GradientImage& out);

}  // namespace reference
}  // namespace moccd
