// Fixed-size numeric types of the tracker core. Real is the scalar of every estimator; the
// performance work measures float against double before anyone changes it.
#pragma once

#include <Eigen/Core>

#include "moccd/capacity.hpp"

namespace moccd {

using Real = double;

using Vec2 = Eigen::Matrix<Real, 2, 1>;
using Vec3 = Eigen::Matrix<Real, 3, 1>;
using Mat2 = Eigen::Matrix<Real, 2, 2>;
using Mat3 = Eigen::Matrix<Real, 3, 3>;
using Mat23 = Eigen::Matrix<Real, 2, 3>;
using Mat34 = Eigen::Matrix<Real, 3, 4>;
using Mat4 = Eigen::Matrix<Real, 4, 4>;

inline constexpr int kPhiDim = capacity::kPhiDim;
using Phi = Eigen::Matrix<Real, kPhiDim, 1>;
using PhiCov = Eigen::Matrix<Real, kPhiDim, kPhiDim>;
using Mat2x9 = Eigen::Matrix<Real, 2, kPhiDim>;
using Mat3x9 = Eigen::Matrix<Real, 3, kPhiDim>;
using Row9 = Eigen::Matrix<Real, 1, kPhiDim>;

// Named indices into phi (paper Eq. 4).
enum PhiIndex : int {
  kP1x = 0, kP1y = 1, kP1z = 2,
  kAlpha1 = 3, kBeta1 = 4,   // forearm direction: Rz(beta1) * Ry(alpha1) * x
  kAlpha2 = 5, kBeta2 = 6,   // hand direction, absolute in the world frame
  kR1 = 7, kR4 = 8,          // radius at the elbow and at the wrist (hand side)
};

// The three points the ground truth and the robot cell care about.
struct LimbPoints {
  Vec3 p1;  // elbow: the beginning of the forearm
  Vec3 p2;  // wrist
  Vec3 p3;  // fingertip
};

}  // namespace moccd
