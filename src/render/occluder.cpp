#include "render/occluder.hpp"

#include <algorithm>
#include <cmath>

namespace moccd {
namespace render {

Occluder make_occluder(double limb_distance, double duration) {
  Occluder o;
  o.depth = 0.5 * limb_distance;
  o.x_start = -1.1 * o.depth;
  o.x_end = 1.1 * o.depth;
  o.t_start = 0.25 * duration;
  o.t_end = 0.75 * duration;
  return o;
}

double occluder_x(const Occluder& o, double time) {
  if (time <= o.t_start) return o.x_start;
  if (time >= o.t_end) return o.x_end;
  return o.x_start + (o.x_end - o.x_start) * (time - o.t_start) / (o.t_end - o.t_start);
}

namespace {

// Where the ray from `origin` along `d` first meets the pole's surface: its outward normal.
bool hit_pole(const Vec3& origin, const Vec3& d, double axis_x, const Occluder& o, Vec3* normal) {
  // The cylinder is vertical: intersect in the x-z plane.
  const double ox = origin.x() - axis_x, oz = origin.z() - o.depth;
  const double a = d.x() * d.x() + d.z() * d.z();
  if (a <= 0) return false;
  const double b = 2 * (ox * d.x() + oz * d.z());
  const double c = ox * ox + oz * oz - o.radius * o.radius;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return false;
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  if (t <= 0) return false;
  *normal = Vec3((ox + t * d.x()) / o.radius, 0, (oz + t * d.z()) / o.radius);
  return true;
}

}  // namespace

PixelBox paint_occluder(const Occluder& o, double time, const CameraRays& rays, const Lighting& light,
                        Image& image, std::vector<std::uint8_t>* labels) {
  const double axis_x = occluder_x(o, time);
  PixelBox box{rays.width(), rays.height(), 0, 0};
  constexpr int kSamples = 4;
  for (int y = 0; y < rays.height(); ++y) {
    for (int x = 0; x < rays.width(); ++x) {
      double sum = 0;
      int hits = 0;
      for (int s = 0; s < kSamples; ++s) {
        const Vec3 d = rays.ray(x - 0.5 + (s + 0.5) / kSamples, y);
        Vec3 normal;
        if (!hit_pole(rays.centre(), d, axis_x, o, &normal)) continue;
        sum += shade(normal, o.albedo, 0.1, d, light);
        ++hits;
      }
      if (hits == 0) continue;
      const double coverage = static_cast<double>(hits) / kSamples;
      image.at(x, y) = static_cast<float>((1 - coverage) * image.at(x, y) + sum / kSamples);
      Vec3 normal;
      if (labels != nullptr && hit_pole(rays.centre(), rays.pixel_ray(x, y), axis_x, o, &normal))
        (*labels)[static_cast<std::size_t>(y) * static_cast<std::size_t>(rays.width()) + static_cast<std::size_t>(x)] = 0;
      box = PixelBox{std::min(box.x0, x), std::min(box.y0, y), std::max(box.x1, x + 1), std::max(box.y1, y + 1)};
    }
  }
  return box;
}

}  // namespace render
}  // namespace moccd
