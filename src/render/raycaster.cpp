#include "render/raycaster.hpp"

#include <algorithm>
#include <cmath>

namespace moccd {
namespace render {

CameraRays::CameraRays(const Camera& camera)
    : width_(camera.intrinsics().width), height_(camera.intrinsics().height), centre_(camera.center_world()) {
  dirs_.resize(static_cast<std::size_t>(width_) * height_ * 3);
  const Mat3 R_world_cam = camera.R().transpose();
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      Vec3 ray_cam(0, 0, 1);
      if (!camera.pixel_to_ray(Vec2(x, y), &ray_cam)) {
        // Beyond the valid radius: aim at the optical axis rather than leave a hole (the
        // standard rigs have every pixel inside it).
        ray_cam = Vec3(0, 0, 1);
      }
      const Vec3 w = R_world_cam * ray_cam;
      float* d = &dirs_[(static_cast<std::size_t>(y) * width_ + x) * 3];
      d[0] = static_cast<float>(w.x());
      d[1] = static_cast<float>(w.y());
      d[2] = static_cast<float>(w.z());
    }
  }
  const Vec3 a = pixel_ray(width_ / 2, height_ / 2), b = pixel_ray(width_ / 2 + 1, height_ / 2);
  pixel_angle_ = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

Vec3 CameraRays::pixel_ray(int x, int y) const {
  const float* d = &dirs_[(static_cast<std::size_t>(y) * width_ + x) * 3];
  return Vec3(d[0], d[1], d[2]);
}

Vec3 CameraRays::ray(double x, double y) const {
  const double cx = std::clamp(x, 0.0, width_ - 1.0), cy = std::clamp(y, 0.0, height_ - 1.0);
  const int x0 = std::min(static_cast<int>(cx), width_ - 2), y0 = std::min(static_cast<int>(cy), height_ - 2);
  // Extrapolate linearly beyond the outer pixel centres (the outer half pixel).
  const double ax = x - x0, ay = y - y0;
  const Vec3 r = (1 - ay) * ((1 - ax) * pixel_ray(x0, y0) + ax * pixel_ray(x0 + 1, y0)) +
                 ay * ((1 - ax) * pixel_ray(x0, y0 + 1) + ax * pixel_ray(x0 + 1, y0 + 1));
  return r.normalized();
}

double shade(const Vec3& n, double albedo, double specular, const Vec3& view_dir, const Lighting& light) {
  const double lambert = std::max(0.0, n.dot(light.to_light));
  double value = albedo * (light.ambient + light.diffuse * lambert);
  if (specular > 0 && lambert > 0) {
    const Vec3 h = (light.to_light - view_dir).normalized();
    value += specular * std::pow(std::max(0.0, n.dot(h)), 40.0);
  }
  return value;
}

void render_background_rows(const StaticScene& scene, const CameraRays& rays, const Lighting& light,
                            int samples, int y0, int y1, BackgroundView& view) {
  for (int y = y0; y < y1; ++y) {
    for (int x = 0; x < rays.width(); ++x) {
      double sum = 0;
      for (int sy = 0; sy < samples; ++sy) {
        for (int sx = 0; sx < samples; ++sx) {
          const double px = x - 0.5 + (sx + 0.5) / samples, py = y - 0.5 + (sy + 0.5) / samples;
          const Vec3 d = rays.ray(px, py);
          SurfaceHit hit;
          if (scene.trace(rays.centre(), d, &hit)) sum += shade(hit.normal, hit.albedo, hit.specular, d, light);
        }
      }
      view.radiance.at(x, y) = static_cast<float>(sum / (samples * samples));
      SurfaceHit centre;
      scene.trace(rays.centre(), rays.pixel_ray(x, y), &centre);
      view.depth.at(x, y) = static_cast<float>(std::min(centre.t, 1e6));
    }
  }
}

PixelBox actor_box(const Actor& actor, const Camera& camera) {
  const CameraIntrinsics& in = camera.intrinsics();
  PixelBox box{in.width, in.height, 0, 0};
  const PixelBox all{0, 0, in.width, in.height};
  for (const Primitive& p : actor.primitives()) {
    Vec2 pixel;
    const Vec3 c_cam = camera.R() * p.bound_center + camera.t();
    if (camera.project(p.bound_center, &pixel) != Projection::kOk || c_cam.z() <= p.bound_radius) {
      // The sphere reaches the edge of the valid view or the camera: trace everything.
      if (c_cam.z() > -p.bound_radius) return all;
      continue;
    }
    // Barrel distortion only shrinks distances from the centre; 1.25 covers the rest generously.
    const double r = 1.25 * std::max(in.fx, in.fy) * p.bound_radius / (c_cam.z() - p.bound_radius) + 3;
    box.x0 = std::min(box.x0, static_cast<int>(std::floor(pixel.x() - r)));
    box.y0 = std::min(box.y0, static_cast<int>(std::floor(pixel.y() - r)));
    box.x1 = std::max(box.x1, static_cast<int>(std::ceil(pixel.x() + r)) + 1);
    box.y1 = std::max(box.y1, static_cast<int>(std::ceil(pixel.y() + r)) + 1);
  }
  box.x0 = std::max(box.x0, 0);
  box.y0 = std::max(box.y0, 0);
  box.x1 = std::min(box.x1, in.width);
  box.y1 = std::min(box.y1, in.height);
  return box;
}

namespace {

// Radiance of one ray: the actor where it is nearer than the static scene, else the background.
double sample(const Actor& actor, const CameraRays& rays, const Lighting& light, const Vec3& d,
              double background, double background_depth, ActorHit* hit) {
  if (actor.trace(rays.centre(), d, background_depth, hit) && hit->t < background_depth) {
    return shade(hit->normal, hit->albedo, hit->specular, d, light);
  }
  hit->hit = false;
  hit->label = 0;
  return background;
}

}  // namespace

void render_actor(const Actor& actor, const CameraRays& rays, const BackgroundView& background,
                  const Lighting& light, const PixelBox& box, Image& image,
                  std::vector<std::uint8_t>* labels) {
  if (box.empty()) return;
  const int bw = box.x1 - box.x0, bh = box.y1 - box.y0;
  std::vector<std::uint8_t> label(static_cast<std::size_t>(bw) * bh, 0);
  std::vector<std::uint8_t> near(static_cast<std::size_t>(bw) * bh, 0);
  std::vector<float> value(static_cast<std::size_t>(bw) * bh, 0);
  const double pixel_angle = rays.pixel_angle();

  // Blocks of kBlock x kBlock pixels are first probed by one ray through their centre: when it
  // passes the actor at more than twice the block's radius (as an angle), the block shows only
  // the static scene. Most of the actor's box is empty, so this saves most rays.
  constexpr int kBlock = 4;
  const double empty_angle = 2.0 * 0.75 * kBlock * pixel_angle;
  for (int by = box.y0; by < box.y1; by += kBlock) {
    for (int bx = box.x0; bx < box.x1; bx += kBlock) {
      const int ex = std::min(bx + kBlock, box.x1), ey = std::min(by + kBlock, box.y1);
      ActorHit probe;
      const double cx = 0.5 * (bx + ex - 1), cy = 0.5 * (by + ey - 1);
      const Vec3 d = rays.ray(cx, cy);
      const bool hit = actor.trace(rays.centre(), d, 1e9, &probe);
      const bool empty = !hit && probe.closest > empty_angle;
      for (int y = by; y < ey; ++y) {
        for (int x = bx; x < ex; ++x) {
          const std::size_t i = static_cast<std::size_t>(y - box.y0) * bw + (x - box.x0);
          if (empty) {
            value[i] = background.radiance.at(x, y);
            continue;
          }
          ActorHit h;
          value[i] = static_cast<float>(sample(actor, rays, light, rays.pixel_ray(x, y), background.radiance.at(x, y),
                                               background.depth.at(x, y), &h));
          label[i] = static_cast<std::uint8_t>(h.label);
          near[i] = !h.hit && h.closest < 1.5 * pixel_angle;
        }
      }
    }
  }

  // Antialiasing: 3 x 3 samples in pixels on a part's outline or grazed by the actor.
  constexpr int kSub = 3;
  for (int y = box.y0; y < box.y1; ++y) {
    for (int x = box.x0; x < box.x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y - box.y0) * bw + (x - box.x0);
      bool edge = near[i] != 0;
      for (int dy = -1; dy <= 1 && !edge; ++dy) {
        for (int dx = -1; dx <= 1 && !edge; ++dx) {
          const int nx = x + dx - box.x0, ny = y + dy - box.y0;
          if (nx < 0 || ny < 0 || nx >= bw || ny >= bh) continue;
          edge = label[static_cast<std::size_t>(ny) * bw + nx] != label[i];
        }
      }
      float out = value[i];
      if (edge) {
        double sum = 0;
        for (int sy = 0; sy < kSub; ++sy) {
          for (int sx = 0; sx < kSub; ++sx) {
            ActorHit hit;
            const Vec3 d = rays.ray(x - 0.5 + (sx + 0.5) / kSub, y - 0.5 + (sy + 0.5) / kSub);
            sum += sample(actor, rays, light, d, background.radiance.at(x, y), background.depth.at(x, y), &hit);
          }
        }
        out = static_cast<float>(sum / (kSub * kSub));
      }
      image.at(x, y) = out;
      if (labels != nullptr) (*labels)[static_cast<std::size_t>(y) * image.width + x] = label[i];
    }
  }
}

}  // namespace render
}  // namespace moccd
