#include "render/texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgcodecs.hpp>

namespace moccd {
namespace render {

bool PhotoTexture::load(const std::string& path, std::string& error) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (image.empty() || image.depth() != CV_8U) {
    error = path + ": cannot read the photograph";
    return false;
  }
  width_ = image.cols;
  height_ = image.rows;
  data_.resize(static_cast<std::size_t>(width_) * height_);
  for (int y = 0; y < height_; ++y) {
    const unsigned char* row = image.ptr<unsigned char>(y);
    for (int x = 0; x < width_; ++x) data_[static_cast<std::size_t>(y) * width_ + x] = row[x] / 255.0f;
  }
  path_ = path;
  return true;
}

double PhotoTexture::sample(double u, double v) const {
  if (data_.empty()) return 0.5;
  const double fx = (u - std::floor(u)) * width_ - 0.5;
  const double fy = (v - std::floor(v)) * height_ - 0.5;
  const int x0 = static_cast<int>(std::floor(fx));
  const int y0 = static_cast<int>(std::floor(fy));
  const double ax = fx - x0, ay = fy - y0;
  auto at = [&](int x, int y) {
    x = (x % width_ + width_) % width_;
    y = (y % height_ + height_) % height_;
    return static_cast<double>(data_[static_cast<std::size_t>(y) * width_ + x]);
  };
  return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) +
         ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
}

namespace {

double lattice(int x, int y, int z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393u + static_cast<std::uint32_t>(y) * 668265263u +
                    static_cast<std::uint32_t>(z) * 2147483647u;
  h = (h ^ (h >> 13)) * 1274126177u;
  h ^= h >> 16;
  return (h & 0xFFFFFF) / 16777215.0;
}

double fade(double t) { return t * t * (3 - 2 * t); }

}  // namespace

double value_noise(const Vec3& p) {
  const int x = static_cast<int>(std::floor(p.x()));
  const int y = static_cast<int>(std::floor(p.y()));
  const int z = static_cast<int>(std::floor(p.z()));
  const double fx = fade(p.x() - x), fy = fade(p.y() - y), fz = fade(p.z() - z);
  double c[2][2];
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      c[i][j] = lattice(x, y + i, z + j) * (1 - fx) + lattice(x + 1, y + i, z + j) * fx;
    }
  }
  const double a = c[0][0] * (1 - fy) + c[1][0] * fy;
  const double b = c[0][1] * (1 - fy) + c[1][1] * fy;
  return a * (1 - fz) + b * fz;
}

double fractal_noise(const Vec3& p, int octaves) {
  double sum = 0, weight = 0, amplitude = 1;
  Vec3 q = p;
  for (int i = 0; i < octaves; ++i) {
    sum += amplitude * value_noise(q);
    weight += amplitude;
    amplitude *= 0.5;
    q = q * 2.03 + Vec3(17.1, 5.3, 11.7);
  }
  return sum / weight;
}

double reflectance(const Material& m, const Vec3& local, double u, double v) {
  const Vec3 s = local / m.scale;
  double pattern = 0;  // in [-1, 1]
  switch (m.pattern) {
    case Material::Pattern::kUniform: pattern = 0; break;
    case Material::Pattern::kPhoto:
      return std::clamp(m.photo != nullptr ? 0.04 + 0.9 * m.photo->sample(u, v) : m.albedo, 0.0, 1.0) *
             (m.albedo / 0.5);
    case Material::Pattern::kStripes: {
      const double phase = s.x() - std::floor(s.x());
      pattern = (phase < 0.45 ? 1.0 : -1.0) * (0.8 + 0.2 * value_noise(s * 3.0));
      break;
    }
    case Material::Pattern::kChecks: {
      const double a = s.x() - std::floor(s.x()), b = s.y() - std::floor(s.y());
      const double c = s.z() - std::floor(s.z());
      const int bands = (a < 0.3 ? 1 : 0) + (b < 0.3 ? 1 : 0) + (c < 0.3 ? 1 : 0);
      pattern = bands == 0 ? -0.6 : (bands == 1 ? 0.3 : 1.0);
      pattern += 0.25 * (value_noise(s * 6.0) - 0.5);
      break;
    }
    case Material::Pattern::kSkin:
      pattern = 2.0 * (fractal_noise(s, 3) - 0.5);
      break;
    case Material::Pattern::kKnit:
      pattern = 2.0 * (0.6 * value_noise(s * 4.0) + 0.4 * value_noise(Vec3(s.x() * 9, s.y(), s.z() * 9)) - 0.5);
      break;
    case Material::Pattern::kConcrete:
      pattern = 2.0 * (fractal_noise(s, 5) - 0.5);
      break;
  }
  return std::clamp(m.albedo * (1.0 + m.contrast * pattern), 0.0, 1.0);
}

}  // namespace render
}  // namespace moccd
