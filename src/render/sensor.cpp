#include "render/sensor.hpp"

#include <algorithm>
#include <cmath>

#include "render/random.hpp"

namespace moccd {
namespace render {
namespace {

std::vector<double> kernel(double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<double> k(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) {
    k[static_cast<std::size_t>(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
    sum += k[static_cast<std::size_t>(i + radius)];
  }
  for (double& v : k) v /= sum;
  return k;
}

}  // namespace

void gaussian_blur_box(const Image& source, Image& target, double sigma, const PixelBox& box) {
  if (sigma <= 0.05 || box.empty()) {
    for (int y = box.y0; y < box.y1; ++y)
      for (int x = box.x0; x < box.x1; ++x) target.at(x, y) = source.at(x, y);
    return;
  }
  const std::vector<double> k = kernel(sigma);
  const int radius = static_cast<int>(k.size() / 2);
  const int w = source.width, h = source.height;
  // Horizontal pass over the rows the vertical pass needs.
  const int ry0 = std::max(0, box.y0 - radius), ry1 = std::min(h, box.y1 + radius);
  Image rows(box.x1 - box.x0, ry1 - ry0);
  for (int y = ry0; y < ry1; ++y) {
    for (int x = box.x0; x < box.x1; ++x) {
      double s = 0;
      for (int i = -radius; i <= radius; ++i) s += k[static_cast<std::size_t>(i + radius)] * source.at(std::clamp(x + i, 0, w - 1), y);
      rows.at(x - box.x0, y - ry0) = static_cast<float>(s);
    }
  }
  for (int y = box.y0; y < box.y1; ++y) {
    for (int x = box.x0; x < box.x1; ++x) {
      double s = 0;
      for (int i = -radius; i <= radius; ++i) {
        const int yy = std::clamp(y + i, 0, h - 1);
        s += k[static_cast<std::size_t>(i + radius)] * rows.at(x - box.x0, yy - ry0);
      }
      target.at(x, y) = static_cast<float>(s);
    }
  }
}

void gaussian_blur(Image& image, double sigma) {
  const Image source = image;
  gaussian_blur_box(source, image, sigma, PixelBox{0, 0, image.width, image.height});
}

Image flat_field(int width, int height, const SensorResponse& response, const SensorModel& model,
                 std::uint64_t seed) {
  Image flat(width, height);
  Random r(hash_key(seed, 0xF1A7));
  const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1);
  const double corner2 = cx * cx + cy * cy;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / corner2;
      const double vignette = 1.0 - response.vignetting * r2 * (0.6 + 0.4 * r2);
      flat.at(x, y) = static_cast<float>(vignette * (1.0 + model.prnu * r.normal()));
    }
  }
  return flat;
}

void expose(const Image& radiance, const Image& flat, const SensorResponse& response,
            const SensorModel& model, int max_value, std::uint64_t seed, std::vector<std::uint16_t>& out) {
  Random r(seed);
  const double scale = max_value / 255.0;  // noise and offsets are specified on the 8-bit scale
  out.resize(radiance.pixels.size());
  for (std::size_t i = 0; i < radiance.pixels.size(); ++i) {
    const double signal = std::max(0.0, model.exposure * response.gain * flat.pixels[i] * radiance.pixels[i]);
    const double sigma = std::sqrt(signal / model.electrons_per_unit + model.read_noise * model.read_noise);
    const double v = (response.offset + signal + sigma * r.normal()) * scale;
    out[i] = static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, static_cast<long>(max_value)));
  }
}

}  // namespace render
}  // namespace moccd
