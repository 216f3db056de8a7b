#include "moccd/camera.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace moccd {

namespace {

bool all_finite(const Mat4& m) {
  for (int i = 0; i < 16; ++i) {
    if (!std::isfinite(m(i))) return false;
  }
  return true;
}

// Slope d r_d / d r of the radial map r_d = r (1 + k1 r^2 + k2 r^4 + k3 r^6).
Real radial_slope(const CameraIntrinsics& in, Real r) {
  const Real r2 = r * r;
  return 1 + r2 * (3 * in.k1 + r2 * (5 * in.k2 + r2 * 7 * in.k3));
}

Real radial_map(const CameraIntrinsics& in, Real r) {
  const Real r2 = r * r;
  return r * (1 + r2 * (in.k1 + r2 * (in.k2 + r2 * in.k3)));
}

// The valid radius (undistorted, normalised): the first r where the radial map's slope drops
// below kMinRadialSlope (the fold, or where it is close), or where the distorted radius reaches
// kCornerRadiusFactor times that of the farthest image corner, whichever comes first. Only the
// radial terms are used: the tangential terms of real lenses are of order 1e-3 and move the fold
// by a negligible amount, while the radial polynomial is what folds.
Real compute_valid_radius(const CameraIntrinsics& in) {
  using namespace camera_limits;
  Real corner = 0;
  for (Real u : {-0.5, in.width - 0.5}) {
    for (Real v : {-0.5, in.height - 0.5}) {
      corner = std::max(corner, std::hypot((u - in.cx) / in.fx, (v - in.cy) / in.fy));
    }
  }
  const Real cap = kCornerRadiusFactor * corner;
  auto beyond = [&](Real r) { return radial_slope(in, r) < kMinRadialSlope || radial_map(in, r) >= cap; };
  // A fine scan finds the first crossing (the slope polynomial may dip and recover, so bisection
  // over the whole range could miss the first fold); bisection then refines it.
  const Real step = 1e-4;
  for (Real r = step; r <= kMaxSearchRadius; r += step) {
    if (!beyond(r)) continue;
    Real lo = r - step, hi = r;
    for (int i = 0; i < 60; ++i) {
      const Real mid = 0.5 * (lo + hi);
      (beyond(mid) ? hi : lo) = mid;
    }
    return lo;
  }
  return kMaxSearchRadius;
}

}  // namespace

Status Camera::init(const CameraIntrinsics& in, const Mat4& T, Message& error) {
  using namespace camera_limits;
  initialised_ = false;
  if (in.width <= 0 || in.height <= 0 || in.width > capacity::kMaxImageWidth ||
      in.height > capacity::kMaxImageHeight) {
    error.set("resolution %dx%d is outside 1..%d x 1..%d", in.width, in.height, capacity::kMaxImageWidth,
              capacity::kMaxImageHeight);
    return Status::kInvalidArgument;
  }
  const Real values[] = {in.fx, in.fy, in.cx, in.cy, in.k1, in.k2, in.p1, in.p2, in.k3};
  for (Real v : values) {
    if (!std::isfinite(v)) {
      error.set("intrinsics or distortion contain a non-finite number");
      return Status::kInvalidArgument;
    }
  }
  if (!(in.fx > 0) || !(in.fy > 0)) {
    error.set("focal lengths must be positive (fx %g, fy %g)", in.fx, in.fy);
    return Status::kInvalidArgument;
  }
  if (!all_finite(T)) {
    error.set("T_cam_world contains a non-finite number");
    return Status::kInvalidArgument;
  }
  if (T(3, 0) != 0 || T(3, 1) != 0 || T(3, 2) != 0 || T(3, 3) != 1) {
    error.set("T_cam_world's last row is (%g %g %g %g), not (0 0 0 1)", T(3, 0), T(3, 1), T(3, 2), T(3, 3));
    return Status::kInvalidArgument;
  }
  const Mat3 R = T.topLeftCorner<3, 3>();
  const Real orthogonality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  const Real det = R.determinant();
  if (orthogonality > kRotationTolerance || std::abs(det - 1) > kRotationTolerance) {
    error.set("T_cam_world's rotation is not a rotation (|R^T R - I| = %.3g, det = %.9g, tolerance %g)",
              orthogonality, det, kRotationTolerance);
    return Status::kInvalidArgument;
  }
  intrinsics_ = in;
  T_cam_world_ = T;
  R_ = R;
  t_ = T.topRightCorner<3, 1>();
  valid_radius_ = compute_valid_radius(in);
  initialised_ = true;
  return Status::kOk;
}

Projection Camera::project(const Vec3& X_world, Vec2* pixel, Mat23* d_pixel_d_world) const {
  if (d_pixel_d_world == nullptr) return project_generic(X_world, pixel);
  // The Jacobian comes from the same code, run on dual numbers seeded with the three coordinates.
  using D = Dual<3>;
  Eigen::Matrix<D, 3, 1> X;
  for (int i = 0; i < 3; ++i) X(i) = D::variable(X_world(i), i);
  Eigen::Matrix<D, 2, 1> p;
  const Projection result = project_generic(X, &p);
  if (result != Projection::kOk) return result;
  for (int r = 0; r < 2; ++r) {
    (*pixel)(r) = p(r).v;
    d_pixel_d_world->row(r) = p(r).d.transpose();
  }
  return result;
}

bool Camera::pixel_to_ray(const Vec2& pixel, Vec3* ray_cam) const {
  using namespace camera_limits;
  if (!initialised_ || !pixel.allFinite()) return false;
  const CameraIntrinsics& in = intrinsics_;
  const Vec2 target((pixel(0) - in.cx) / in.fx, (pixel(1) - in.cy) / in.fy);
  // Newton on distort(x) = target, starting from the distorted point itself (exact without
  // distortion), kept inside the valid radius where the map is one-to-one.
  Vec2 x = target;
  const Real limit = valid_radius_;
  if (x.norm() > limit) x *= limit / x.norm();
  using D = Dual<2>;
  for (int iteration = 0; iteration < kUndistortMaxIterations; ++iteration) {
    D xd, yd;
    distort(D::variable(x(0), 0), D::variable(x(1), 1), &xd, &yd);
    const Vec2 residual(xd.v - target(0), yd.v - target(1));
    if (std::abs(residual(0) * in.fx) < kUndistortTolerancePx &&
        std::abs(residual(1) * in.fy) < kUndistortTolerancePx) {
      if (x.norm() > limit) return false;
      const Vec3 ray(x(0), x(1), 1);
      *ray_cam = ray.normalized();
      return true;
    }
    Mat2 J;
    J.row(0) = xd.d.transpose();
    J.row(1) = yd.d.transpose();
    const Real det = J.determinant();
    if (!(std::abs(det) > 1e-12)) return false;
    Vec2 step = -J.inverse() * residual;
    // Halve steps that leave the valid disc; a pixel beyond the disc's image never converges.
    int halvings = 0;
    while ((x + step).norm() > limit && halvings < 30) {
      step *= 0.5;
      ++halvings;
    }
    x += step;
  }
  return false;
}

bool Camera::in_image(const Vec2& pixel, Real margin) const {
  const Real lo = -0.5 + margin;
  return pixel(0) >= lo && pixel(1) >= lo && pixel(0) <= intrinsics_.width - 0.5 - margin &&
         pixel(1) <= intrinsics_.height - 0.5 - margin;
}

Vec3 Camera::center_world() const { return -R_.transpose() * t_; }

}  // namespace moccd
