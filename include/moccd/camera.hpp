// A calibrated camera: pinhole with OpenCV's radial-tangential distortion (k1, k2, p1, p2, k3)
// and a world-to-camera pose, X_cam = R X_world + t. Conventions follow cv::projectPoints so
// calibration files move between tools unchanged (see dataset-format.md).
//
// The projection is a template on the scalar type: with Real it gives pixels, with Dual<N> (see
// dual.hpp) it also gives their exact derivatives, so the contour's Jacobian and the plain
// projection come from the same code.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "moccd/dual.hpp"
#include "moccd/status.hpp"
#include "moccd/types.hpp"

namespace moccd {

struct CameraIntrinsics {
  int width = 0, height = 0;            // pixels
  Real fx = 0, fy = 0, cx = 0, cy = 0;  // pixels; centre of the top-left pixel is (0,0)
  Real k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  // OpenCV radial-tangential, same order/meaning as cv::projectPoints
};

enum class Projection { kOk, kBehindCamera, kOutsideValidRadius };

namespace camera_limits {
// Points nearer than this in front of the camera (metres along the optical axis) count as behind
// it: the division by depth would amplify noise without bound, and no limb is 1 um from a lens.
inline constexpr Real kMinDepth = 1e-6;
// |R^T R - I| (largest entry) and |det R - 1| a rotation may have. Six significant digits, as
// many calibration tools write, give errors near 1e-6; a matrix off by 1e-5 is still a rotation
// to better than 10 um at 1 m, while a scaled or sheared matrix is far outside this.
inline constexpr Real kRotationTolerance = 1e-5;
// The valid radius ends where the radial map r -> r_d = r (1 + k1 r^2 + k2 r^4 + k3 r^6) has
// slope d r_d / d r below this. Beyond the fold (slope <= 0) a point far outside the view maps
// back inside the image; near it, one distorted pixel spans many undistorted ones and the
// calibration, fitted on the visible field only, is extrapolating. 0.1 keeps undistortion
// conditioned to within a factor of ten.
inline constexpr Real kMinRadialSlope = 0.1;
// Without a fold the valid radius is capped where the distorted radius reaches this multiple of
// the farthest image corner's distorted normalised radius: generous beyond the corners, yet it
// rejects points far off-axis where an extrapolated polynomial means nothing.
inline constexpr Real kCornerRadiusFactor = 1.5;
// Largest undistorted normalised radius ever searched (tan of about 84 degrees).
inline constexpr Real kMaxSearchRadius = 10.0;
// pixel_to_ray stops when the reprojection of its answer is this close to the pixel.
inline constexpr Real kUndistortTolerancePx = 1e-10;
inline constexpr int kUndistortMaxIterations = 50;
}  // namespace camera_limits

class Camera {
 public:
  // T_cam_world maps world to camera: X_cam = R X_world + t (OpenCV convention). Validates (finite,
  // positive focal lengths, R a rotation within tolerance, resolution within capacity) and computes
  // the valid distortion radius. May be called at init only.
  Status init(const CameraIntrinsics& intrinsics, const Mat4& T_cam_world, Message& error);

  // Pixel of a world point (distorted image coordinates) and optionally d pixel / d X_world (2x3).
  // kBehindCamera when z <= camera_limits::kMinDepth; kOutsideValidRadius when the undistorted
  // normalised radius exceeds valid_radius() (then the pixel is meaningless and not written). No
  // heap, no NaN or overflow for any finite input of magnitude below 1e300.
  Projection project(const Vec3& X_world, Vec2* pixel, Mat23* d_pixel_d_world = nullptr) const;

  // The same projection on any scalar type (Real or Dual<N>): the one implementation.
  template <typename T>
  Projection project_generic(const Eigen::Matrix<T, 3, 1>& X_world, Eigen::Matrix<T, 2, 1>* pixel) const;

  // Distorted normalised coordinates of undistorted ones (the OpenCV model), on any scalar.
  template <typename T>
  void distort(const T& x, const T& y, T* xd, T* yd) const;

  // Unit ray in the CAMERA frame through a pixel (Newton undistortion, converged to
  // camera_limits::kUndistortTolerancePx); false if it does not converge or the pixel lies beyond
  // the valid radius.
  bool pixel_to_ray(const Vec2& pixel, Vec3* ray_cam) const;

  // Whether a pixel lies on the sensor, at least `margin` pixels inside its border. Pixel centres
  // run from 0 to width - 1, so the sensor covers [-0.5, width - 0.5] x [-0.5, height - 0.5].
  bool in_image(const Vec2& pixel, Real margin = 0) const;

  Vec3 center_world() const;  // camera centre in the world frame: -R^T t
  const Mat3& R() const { return R_; }
  const Vec3& t() const { return t_; }
  const Mat4& T_cam_world() const { return T_cam_world_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  Real valid_radius() const { return valid_radius_; }  // in undistorted normalised coordinates
  bool initialised() const { return initialised_; }

 private:
  CameraIntrinsics intrinsics_;
  Mat4 T_cam_world_ = Mat4::Identity();
  Mat3 R_ = Mat3::Identity();
  Vec3 t_ = Vec3::Zero();
  Real valid_radius_ = 0;
  bool initialised_ = false;
};

template <typename T>
void Camera::distort(const T& x, const T& y, T* xd, T* yd) const {
  const CameraIntrinsics& in = intrinsics_;
  const T r2 = x * x + y * y;
  const T radial = 1.0 + r2 * (in.k1 + r2 * (in.k2 + r2 * in.k3));
  const T xy2 = 2.0 * (x * y);
  *xd = x * radial + in.p1 * xy2 + in.p2 * (r2 + 2.0 * (x * x));
  *yd = y * radial + in.p1 * (r2 + 2.0 * (y * y)) + in.p2 * xy2;
}

template <typename T>
Projection Camera::project_generic(const Eigen::Matrix<T, 3, 1>& X, Eigen::Matrix<T, 2, 1>* pixel) const {
  // Written out rather than as R * X so a Real matrix can multiply a dual vector.
  const T xc = R_(0, 0) * X(0) + R_(0, 1) * X(1) + R_(0, 2) * X(2) + t_(0);
  const T yc = R_(1, 0) * X(0) + R_(1, 1) * X(1) + R_(1, 2) * X(2) + t_(1);
  const T zc = R_(2, 0) * X(0) + R_(2, 1) * X(1) + R_(2, 2) * X(2) + t_(2);
  const Real z = value_of(zc);
  if (!(z > camera_limits::kMinDepth)) return Projection::kBehindCamera;
  // Rejecting far lateral points before dividing keeps huge offsets from overflowing.
  const Real lateral_limit = valid_radius_ * z;
  if (!(std::abs(value_of(xc)) <= lateral_limit && std::abs(value_of(yc)) <= lateral_limit)) {
    return Projection::kOutsideValidRadius;
  }
  const T x = xc / zc;
  const T y = yc / zc;
  const Real r2 = value_of(x) * value_of(x) + value_of(y) * value_of(y);
  if (!(r2 <= valid_radius_ * valid_radius_)) return Projection::kOutsideValidRadius;
  T xd, yd;
  distort(x, y, &xd, &yd);
  (*pixel)(0) = intrinsics_.fx * xd + intrinsics_.cx;
  (*pixel)(1) = intrinsics_.fy * yd + intrinsics_.cy;
  return Projection::kOk;
}

}  // namespace moccd
