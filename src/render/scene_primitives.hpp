// The static part of a scene: textured planes (walls, posters, partitions), boxes, cylinders and
// bars, intersected analytically. It is rendered once per camera and reused for every frame.
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "moccd/types.hpp"
#include "render/texture.hpp"

namespace moccd {
namespace render {

// What a ray hit: distance along the (unit) ray, the surface normal facing the ray, reflectance.
struct SurfaceHit {
  double t = std::numeric_limits<double>::infinity();
  Vec3 normal = Vec3::UnitZ();
  double albedo = 0;
  double specular = 0;
  int label = 0;  // 0 for the static scene; actor parts have their own labels
};

// A parallelogram origin + a edge_u + b edge_v, a, b in [0, 1]; a photograph spans it once.
struct Quad {
  Vec3 origin, edge_u, edge_v;
  Material material;
};

// An oriented box: `axes` holds the box's unit axes as columns, `half` its half extents.
struct Box {
  Vec3 center;
  Mat3 axes = Mat3::Identity();
  Vec3 half;
  Material material;
};

// A closed cylinder from `base` along the unit `axis` for `length` metres.
struct Cylinder {
  Vec3 base, axis;
  double radius = 0, length = 0;
  Material material;
};

bool intersect(const Quad& quad, const Vec3& origin, const Vec3& dir, SurfaceHit* hit);
bool intersect(const Box& box, const Vec3& origin, const Vec3& dir, SurfaceHit* hit);
bool intersect(const Cylinder& cylinder, const Vec3& origin, const Vec3& dir, SurfaceHit* hit);

struct StaticScene {
  std::vector<Quad> quads;
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;

  // The nearest hit (hit->t infinite when nothing is hit).
  bool trace(const Vec3& origin, const Vec3& dir, SurfaceHit* hit) const;
};

}  // namespace render
}  // namespace moccd
