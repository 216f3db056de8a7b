#include "render/scene_primitives.hpp"

#include <cmath>

namespace moccd {
namespace render {

namespace {

void face_ray(const Vec3& dir, Vec3* normal) {
  if (normal->dot(dir) > 0) *normal = -*normal;
}

}  // namespace

bool intersect(const Quad& q, const Vec3& origin, const Vec3& dir, SurfaceHit* hit) {
  Vec3 n = q.edge_u.cross(q.edge_v);
  const double denom = n.dot(dir);
  if (std::abs(denom) < 1e-12) return false;
  const double t = n.dot(q.origin - origin) / denom;
  if (t <= 1e-6 || t >= hit->t) return false;
  const Vec3 p = origin + t * dir - q.origin;
  // Coordinates in the (possibly non-orthogonal) edge basis.
  const double uu = q.edge_u.dot(q.edge_u), uv = q.edge_u.dot(q.edge_v), vv = q.edge_v.dot(q.edge_v);
  const double pu = p.dot(q.edge_u), pv = p.dot(q.edge_v);
  const double det = uu * vv - uv * uv;
  const double a = (pu * vv - pv * uv) / det;
  const double b = (pv * uu - pu * uv) / det;
  if (a < 0 || a > 1 || b < 0 || b > 1) return false;
  n.normalize();
  face_ray(dir, &n);
  hit->t = t;
  hit->normal = n;
  hit->albedo = reflectance(q.material, p, a, b);
  hit->specular = q.material.specular;
  hit->label = 0;
  return true;
}

bool intersect(const Box& box, const Vec3& origin, const Vec3& dir, SurfaceHit* hit) {
  const Vec3 o = box.axes.transpose() * (origin - box.center);
  const Vec3 d = box.axes.transpose() * dir;
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d(i)) < 1e-12) {
      if (std::abs(o(i)) > box.half(i)) return false;
      continue;
    }
    double t0 = (-box.half(i) - o(i)) / d(i);
    double t1 = (box.half(i) - o(i)) / d(i);
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis = i;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  if (axis < 0 || t_near <= 1e-6 || t_near >= hit->t) return false;
  const Vec3 p = o + t_near * d;
  Vec3 n_local = Vec3::Zero();
  n_local(axis) = p(axis) > 0 ? 1 : -1;
  // Face coordinates for photographs: the two other axes, scaled to [0, 1].
  const int a = (axis + 1) % 3, b = (axis + 2) % 3;
  const double u = (p(a) + box.half(a)) / (2 * box.half(a));
  const double v = (p(b) + box.half(b)) / (2 * box.half(b));
  hit->t = t_near;
  hit->normal = box.axes * n_local;
  hit->albedo = reflectance(box.material, p, u, v) * (0.92 + 0.08 * axis / 2.0);
  hit->specular = box.material.specular;
  hit->label = 0;
  return true;
}

bool intersect(const Cylinder& c, const Vec3& origin, const Vec3& dir, SurfaceHit* hit) {
  const Vec3 w = origin - c.base;
  const double dd = dir.dot(c.axis), wd = w.dot(c.axis);
  const Vec3 dp = dir - dd * c.axis, wp = w - wd * c.axis;
  bool found = false;
  const double A = dp.squaredNorm(), B = 2 * dp.dot(wp), C = wp.squaredNorm() - c.radius * c.radius;
  if (A > 1e-14) {
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      for (double t : {(-B - sq) / (2 * A), (-B + sq) / (2 * A)}) {
        if (t <= 1e-6 || t >= hit->t) continue;
        const double h = wd + t * dd;
        if (h < 0 || h > c.length) continue;
        const Vec3 p = origin + t * dir;
        Vec3 n = (p - c.base - h * c.axis) / c.radius;
        face_ray(dir, &n);
        const Vec3 radial = (p - c.base - h * c.axis);
        const double angle = std::atan2(radial.dot(c.axis.unitOrthogonal()),
                                        radial.dot(c.axis.cross(c.axis.unitOrthogonal())));
        hit->t = t;
        hit->normal = n;
        hit->albedo = reflectance(c.material, Vec3(h, angle * c.radius, 0), angle / 6.2832 + 0.5,
                                  h / c.length);
        hit->specular = c.material.specular;
        hit->label = 0;
        found = true;
        break;
      }
    }
  }
  // End caps.
  if (std::abs(dd) > 1e-12) {
    for (double h : {0.0, c.length}) {
      const double t = (h - wd) / dd;
      if (t <= 1e-6 || t >= hit->t) continue;
      const Vec3 p = origin + t * dir;
      const Vec3 r = p - c.base - h * c.axis;
      if (r.squaredNorm() > c.radius * c.radius) continue;
      Vec3 n = c.axis;
      face_ray(dir, &n);
      hit->t = t;
      hit->normal = n;
      hit->albedo = reflectance(c.material, r, 0.5, 0.5) * 0.9;
      hit->specular = c.material.specular;
      hit->label = 0;
      found = true;
    }
  }
  return found;
}

bool StaticScene::trace(const Vec3& origin, const Vec3& dir, SurfaceHit* hit) const {
  bool any = false;
  for (const Quad& q : quads) any = intersect(q, origin, dir, hit) || any;
  for (const Box& b : boxes) any = intersect(b, origin, dir, hit) || any;
  for (const Cylinder& c : cylinders) any = intersect(c, origin, dir, hit) || any;
  return any;
}

}  // namespace render
}  // namespace moccd
