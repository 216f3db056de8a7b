// Ray casting through the calibrated cameras. Every ray comes from Camera::pixel_to_ray of the rig
// that is written to rig.yaml, so the images and the calibration share one convention. The static
// scene is rendered once per camera with full supersampling; each frame only the actor's screen
// box is traced, one ray a pixel, with 4x4 supersampling where an edge is found.
#pragma once

#include <cstdint>
#include <vector>

#include "moccd/camera.hpp"
#include "render/actor.hpp"
#include "render/scene_primitives.hpp"

namespace moccd {
namespace render {

// World-frame unit rays through the pixel centres of one camera.
class CameraRays {
 public:
  explicit CameraRays(const Camera& camera);
  int width() const { return width_; }
  int height() const { return height_; }
  const Vec3& centre() const { return centre_; }
  // The ray through any point of the sensor (bilinear between pixel centres, renormalised).
  Vec3 ray(double x, double y) const;
  Vec3 pixel_ray(int x, int y) const;
  // Angle between neighbouring pixel rays at the image centre (about 1 / f).
  double pixel_angle() const { return pixel_angle_; }

 private:
  int width_, height_;
  Vec3 centre_;
  double pixel_angle_ = 0;
  std::vector<float> dirs_;  // 3 per pixel
};

struct Lighting {
  Vec3 to_light = Vec3(-0.3, -0.8, -0.5).normalized();  // towards a lamp above, left, front
  double ambient = 0.35;
  double diffuse = 0.75;
};

// Lambertian reflection plus a Blinn highlight.
double shade(const Vec3& normal, double albedo, double specular, const Vec3& view_dir, const Lighting& light);

struct Image {
  int width = 0, height = 0;
  std::vector<float> pixels;
  Image() = default;
  Image(int w, int h, float value = 0) : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, value) {}
  float& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  float at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

// The static scene as one camera sees it: radiance (samples x samples per pixel) and the ray
// length of the centre sample (for depth tests against the actor).
struct BackgroundView {
  Image radiance;
  Image depth;
};
// Renders rows [y0, y1) of `view` (sized by the caller), samples x samples per pixel.
void render_background_rows(const StaticScene& scene, const CameraRays& rays, const Lighting& light,
                            int samples, int y0, int y1, BackgroundView& view);

// Pixel rectangle [x0, x1) x [y0, y1).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

// Where the actor can appear in this camera (bounding spheres projected, plus a margin).
PixelBox actor_box(const Actor& actor, const Camera& camera);

// Traces the actor inside `box` and writes actor-over-background radiance into `image` (which
// must hold the background already) and, when `labels` is given, the part label of each pixel's
// centre ray (0 where the static scene is seen).
void render_actor(const Actor& actor, const CameraRays& rays, const BackgroundView& background,
                  const Lighting& light, const PixelBox& box, Image& image,
                  std::vector<std::uint8_t>* labels);

}  // namespace render
}  // namespace moccd
