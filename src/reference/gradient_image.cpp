#include "moccd/reference/gradient_image.hpp"

#include <algorithm>
#include <cmath>

namespace moccd {
namespace reference {

namespace {

int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }

// Gives `out` the size of `image` and returns its pixel count; an invalid view clears `out` and
// gives 0.
std::size_t size_like(const ImageView& image, GradientImage& out) {
  if (!image.valid() || image.max_value == 0) {
    out.clear();
    return 0;
  }
  out.width = image.width;
  out.height = image.height;
  return static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
}

}  // namespace

Real GradientImage::magnitude_at(Real x, Real y) const {
  if (!(x >= 0 && y >= 0 && x <= width - 1 && y <= height - 1)) return 0;
  const int x0 = std::min(static_cast<int>(x), width - 2 < 0 ? 0 : width - 2);
  const int y0 = std::min(static_cast<int>(y), height - 2 < 0 ? 0 : height - 2);
  const int x1 = std::min(x0 + 1, width - 1);
  const int y1 = std::min(y0 + 1, height - 1);
  const Real fx = x - x0;
  const Real fy = y - y0;
  const Real top = (1 - fx) * magnitude[index(x0, y0)] + fx * magnitude[index(x1, y0)];
  const Real bottom = (1 - fx) * magnitude[index(x0, y1)] + fx * magnitude[index(x1, y1)];
  return (1 - fy) * top + fy * bottom;
}

void sobel_gradient(const ImageView& image, GradientImage& out) {
  const std::size_t n = size_like(image, out);
  if (n == 0) return;
  const int w = image.width;
  const int h = image.height;
  out.gx.resize(n);
  out.gy.resize(n);
  const float scale = 1.0f / (8.0f * static_cast<float>(image.max_value));
  for (int y = 0; y < h; ++y) {
    const int ym = clamp_index(y - 1, h);
    const int yp = clamp_index(y + 1, h);
    for (int x = 0; x < w; ++x) {
      const int xm = clamp_index(x - 1, w);
      const int xp = clamp_index(x + 1, w);
      const int a = image.at(xm, ym), b = image.at(x, ym), c = image.at(xp, ym);
      const int d = image.at(xm, y), f = image.at(xp, y);
      const int g = image.at(xm, yp), k = image.at(x, yp), l = image.at(xp, yp);
      const int sx = (c + 2 * f + l) - (a + 2 * d + g);
      const int sy = (g + 2 * k + l) - (a + 2 * b + c);
      out.gx[out.index(x, y)] = static_cast<float>(sx) * scale;
      out.gy[out.index(x, y)] = static_cast<float>(sy) * scale;
    }
  }
}

void smoothed_gradient_magnitude(const ImageView& image, Real sigma_px, std::vector<float>& scratch,
                                 GradientImage& out) {
  const std::size_t n = size_like(image, out);
  if (n == 0 || !(sigma_px > 0)) {
    out.clear();
    return;
  }
  const int w = image.width;
  const int h = image.height;
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma_px)));
  std::vector<float> kernel(static_cast<std::size_t>(2 * radius + 1));
  float sum = 0;
  for (int i = -radius; i <= radius; ++i) {
    const float v = static_cast<float>(std::exp(-0.5 * (i * i) / (sigma_px * sigma_px)));
    kernel[static_cast<std::size_t>(i + radius)] = v;
    sum += v;
  }
  const float scale = 1.0f / static_cast<float>(image.max_value);
  for (float& v : kernel) v /= sum;
  // Horizontal pass into scratch: each row converted once into a buffer padded by replication, so
  // the inner loops carry no border tests (and vectorise).
  scratch.resize(n);
  std::vector<float> row(static_cast<std::size_t>(w + 2 * radius));
  for (int y = 0; y < h; ++y) {
    for (int x = -radius; x < w + radius; ++x) {
      row[static_cast<std::size_t>(x + radius)] = static_cast<float>(image.at(clamp_index(x, w), y)) * scale;
    }
    float* dst = &scratch[out.index(0, y)];
    for (int x = 0; x < w; ++x) dst[x] = 0;
    for (int i = 0; i <= 2 * radius; ++i) {
      const float k = kernel[static_cast<std::size_t>(i)];
      const float* src = &row[static_cast<std::size_t>(i)];
      for (int x = 0; x < w; ++x) dst[x] += k * src[x];
    }
  }
  // Vertical pass into out.smoothed, a row at a time.
  out.smoothed.resize(n);
  for (int y = 0; y < h; ++y) {
    float* dst = &out.smoothed[out.index(0, y)];
    for (int x = 0; x < w; ++x) dst[x] = 0;
    for (int i = -radius; i <= radius; ++i) {
      const float k = kernel[static_cast<std::size_t>(i + radius)];
      const float* src = &scratch[out.index(0, clamp_index(y + i, h))];
      for (int x = 0; x < w; ++x) dst[x] += k * src[x];
    }
  }
  out.magnitude.resize(n);
  const std::vector<float>& smooth = out.smoothed;
  for (int y = 0; y < h; ++y) {
    const int ym = clamp_index(y - 1, h);
    const int yp = clamp_index(y + 1, h);
    for (int x = 0; x < w; ++x) {
      const int xm = clamp_index(x - 1, w);
      const int xp = clamp_index(x + 1, w);
      const float dx = 0.5f * (smooth[out.index(xp, y)] - smooth[out.index(xm, y)]);
      const float dy = 0.5f * (smooth[out.index(x, yp)] - smooth[out.index(x, ym)]);
      out.magnitude[out.index(x, y)] = std::sqrt(dx * dx + dy * dy);
    }
  }
}

}  // namespace reference
}  // namespace moccd
