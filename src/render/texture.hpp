// Surface appearance: photographs (for background planes and printed boxes), solid procedural
// patterns (sleeves, skin, painted walls, metal) and the material that picks one.
#pragma once

#include <string>
#include <vector>

#include "moccd/types.hpp"

namespace moccd {
namespace render {

// A grey-scale photograph as reflectance in [0, 1], sampled bilinearly and repeated.
class PhotoTexture {
 public:
  // Reads any format OpenCV reads; false with a message naming the file when it cannot.
  bool load(const std::string& path, std::string& error);
  double sample(double u, double v) const;  // u, v in [0, 1] cover the image once
  int width() const { return width_; }
  int height() const { return height_; }
  const std::string& path() const { return path_; }

 private:
  std::vector<float> data_;
  int width_ = 0, height_ = 0;
  std::string path_;
};

// Smooth value noise in [0, 1] on a unit lattice, and its fractal sum (octaves halve the scale).
double value_noise(const Vec3& p);
double fractal_noise(const Vec3& p, int octaves);

struct Material {
  enum class Pattern {
    kUniform,  // plain paint
    kPhoto,    // a photograph mapped by (u, v)
    kStripes,  // fabric stripes across the local x axis (a sleeve's rings)
    kChecks,   // woven check (solid, so it follows any surface)
    kSkin,     // bare skin: mottled, low contrast
    kKnit,     // fine knit: high-frequency noise
    kConcrete, // painted wall or floor: coarse stains
  };
  Pattern pattern = Pattern::kUniform;
  double albedo = 0.5;        // mean reflectance
  double contrast = 0.3;      // pattern amplitude as a fraction of albedo
  double scale = 0.02;        // pattern period in metres (photo: metres per image width)
  double specular = 0.0;      // strength of a Blinn highlight (metal)
  const PhotoTexture* photo = nullptr;
};

// A patterned material without photograph or highlight.
inline Material make_material(Material::Pattern pattern, double albedo, double contrast, double scale) {
  Material m;
  m.pattern = pattern;
  m.albedo = albedo;
  m.contrast = contrast;
  m.scale = scale;
  return m;
}

// Reflectance of a material at a point given in the surface's own frame (`local`) and its
// surface coordinates (`uv`, photographs only).
double reflectance(const Material& material, const Vec3& local, double u, double v);

}  // namespace render
}  // namespace moccd
