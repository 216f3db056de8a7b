// Signed distance functions of the actor's building blocks, in each block's local frame, and the
// smooth union that joins them into one skin. Distances are exact or lower bounds (Lipschitz close
// to 1), as sphere tracing needs.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "moccd/types.hpp"

namespace moccd {
namespace render {

inline double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// Polynomial smooth minimum: the union of two shapes with a fillet of size about k.
inline double smooth_min(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

// A cone with rounded ends from the origin (radius r1) to (length, 0, 0) (radius r2): exact.
inline double sd_round_cone(const Vec3& p, double length, double r1, double r2) {
  const double qx = std::sqrt(p.y() * p.y() + p.z() * p.z());
  const double qy = p.x();
  const double b = (r1 - r2) / length;
  const double a = std::sqrt(std::max(1 - b * b, 0.0));
  const double k = qx * (-b) + qy * a;  // dot(q, (-b, a))
  if (k < 0) return std::sqrt(qx * qx + qy * qy) - r1;
  if (k > a * length) return std::sqrt(qx * qx + (qy - length) * (qy - length)) - r2;
  return qx * a + qy * b - r1;
}

// Box of half extents `half` with edges rounded by `r` (r <= every half extent): exact.
inline double sd_round_box(const Vec3& p, const Vec3& half, double r) {
  const Vec3 q = p.cwiseAbs() - half + Vec3::Constant(r);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - r;
}

// Ellipsoid of semi-axes `r`: a close lower bound (exact on the surface).
inline double sd_ellipsoid(const Vec3& p, const Vec3& r) {
  const double k0 = p.cwiseQuotient(r).norm();
  const double k1 = p.cwiseQuotient(r.cwiseProduct(r)).norm();
  return k1 > 0 ? k0 * (k0 - 1) / k1 : -r.minCoeff();
}

// Cylinder about the local y axis, radius r, from y = -h to y = +h: exact.
inline double sd_cylinder_y(const Vec3& p, double r, double h) {
  const double dx = std::sqrt(p.x() * p.x() + p.z() * p.z()) - r;
  const double dy = std::abs(p.y()) - h;
  return std::min(std::max(dx, dy), 0.0) + std::sqrt(std::max(dx, 0.0) * std::max(dx, 0.0) +
                                                      std::max(dy, 0.0) * std::max(dy, 0.0));
}

// A tube along local x from 0 to `length` with an elliptical cross-section whose semi-axes (along
// y and z) follow a smooth anatomical profile: near the elbow wide and round with a muscle bulge,
// towards the wrist narrow and flat. The ends are cut flat (joints cover them).
struct TubeProfile {
  double length = 0.27;
  double y0 = 0.044, z0 = 0.039;  // semi-axes at the elbow end
  double y1 = 0.029, z1 = 0.019;  // semi-axes at the wrist end
  double bulge = 0.005;           // extra radius of the muscle belly
  double bulge_at = 0.22;         // its position as a fraction of the length
  double start = 0.0;             // cut planes (fractions of the length)
  double end = 1.0;

  void semi_axes(double t, double* sy, double* sz) const {
    const double s = smoothstep(0.08, 1.0, t);
    const double g = bulge * std::exp(-((t - bulge_at) / 0.16) * ((t - bulge_at) / 0.16));
    *sy = y0 + (y1 - y0) * s + g;
    *sz = z0 + (z1 - z0) * s + 0.8 * g;
  }
};

inline double sd_tube(const Vec3& p, const TubeProfile& profile) {
  const double t = std::clamp(p.x() / profile.length, 0.0, 1.0);
  double sy, sz;
  profile.semi_axes(t, &sy, &sz);
  const double k = std::sqrt((p.y() / sy) * (p.y() / sy) + (p.z() / sz) * (p.z() / sz));
  const double side = (k - 1) * std::min(sy, sz);
  const double cut = std::max(profile.start * profile.length - p.x(), p.x() - profile.end * profile.length);
  return std::max(side, cut);
}

}  // namespace render
}  // namespace moccd
