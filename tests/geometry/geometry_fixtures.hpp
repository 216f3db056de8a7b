// Shared fixtures of the geometry tests: the person and phi of hand-made poses, an ideal VGA camera,
// seeded random poses and cameras, and the real calibration Debian ships with OpenCV's examples (left_intrinsics.yml, a 640x480 camera, copied here by value
// so the portable tests need no file).
#pragma once

#include <Eigen/Geometry>
#include <random>

#include "moccd/camera.hpp"
#include "moccd/limb_model.hpp"

namespace moccd {
namespace test {

inline constexpr PersonDimensions kPerson{0.27, 0.19};

// phi from its parts: the elbow p1, the forearm's and the hand's angles, the radii r1 and r4.
inline Phi make_phi(const Vec3& p1, Real a1, Real b1, Real a2, Real b2, Real r1, Real r4) {
  Phi phi;
  phi << p1(0), p1(1), p1(2), a1, b1, a2, b2, r1, r4;
  return phi;
}

// An ideal VGA camera: f = 500 px, the principal point at the image centre, no distortion.
inline CameraIntrinsics vga_pinhole() {
  CameraIntrinsics in;
  in.width = 640;
  in.height = 480;
  in.fx = in.fy = 500;
  in.cx = 319.5;
  in.cy = 239.5;
  return in;
}

// camera_matrix and distortion_coefficients of opencv-doc's examples/data/left_intrinsics.yml.
inline CameraIntrinsics left_intrinsics() {
  CameraIntrinsics in;
  in.width = 640;
  in.height = 480;
  in.fx = 5.3591573396163199e+02;
  in.fy = 5.3591573396163199e+02;
  in.cx = 3.4228315473308373e+02;
  in.cy = 2.3557082909788173e+02;
  in.k1 = -2.6637260909660682e-01;
  in.k2 = -3.8588898922304653e-02;
  in.p1 = 1.7831947042852964e-03;
  in.p2 = -2.8122100441115472e-04;
  in.k3 = 2.3839153080878486e-01;
  return in;
}

// A rotation drawn uniformly (a normalised Gaussian quaternion).
inline Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<Real> n(0, 1);
  Eigen::Quaternion<Real> q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

inline Mat4 pose(const Mat3& R, const Vec3& t) {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = t;
  return T;
}

// A camera at `center` looking at `target`, image x roughly along +world x.
inline Mat4 look_at(const Vec3& center, const Vec3& target, const Vec3& up_hint = Vec3(0, 0, 1)) {
  const Vec3 z = (target - center).normalized();
  Vec3 x = z.cross(up_hint);
  if (x.norm() < 1e-6) x = z.cross(Vec3(0, 1, 0));
  x.normalize();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  return pose(R, -R * center);
}

inline Real uniform(std::mt19937& rng, Real lo, Real hi) {
  return std::uniform_real_distribution<Real>(lo, hi)(rng);
}

}  // namespace test
}  // namespace moccd
