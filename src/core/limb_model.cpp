#include "moccd/limb_model.hpp"

#include <algorithm>
#include <cmath>

namespace moccd {

const char* hand_outline_name(HandOutline outline) {
  return outline == HandOutline::kPointing ? "pointing" : "paper";
}

Real wrist_bend(const Phi& phi) {
  const Vec3 forearm = limb_direction(phi(kAlpha1), phi(kBeta1));
  const Vec3 hand = limb_direction(phi(kAlpha2), phi(kBeta2));
  return std::atan2(forearm.cross(hand).norm(), forearm.dot(hand));
}

bool limit_wrist_bend(Phi& phi, Real max_bend) {
  if (!(wrist_bend(phi) > max_bend)) return false;
  const Vec3 forearm = limb_direction(phi(kAlpha1), phi(kBeta1));
  const Vec3 hand = limb_direction(phi(kAlpha2), phi(kBeta2));
  // The direction of the bend: the hand's part across the forearm. A hand folded straight back
  // has none; any direction across the forearm is as good as another then.
  Vec3 across = hand - hand.dot(forearm) * forearm;
  if (across.norm() < 1e-9) across = forearm.unitOrthogonal();
  const Vec3 limited = std::cos(max_bend) * forearm + std::sin(max_bend) * across.normalized();
  // limb_direction is (cos b cos a, sin b cos a, -sin a).
  phi(kAlpha2) = std::asin(std::clamp<Real>(-limited.z(), -1, 1));
  phi(kBeta2) = std::atan2(limited.y(), limited.x());
  return true;
}

LimbPoints limb_points(const Phi& phi, const PersonDimensions& person) {
  const LimbGeometry<Real> g = limb_geometry(phi, person);
  return LimbPoints{g.p1, g.p2, g.p3};
}

LimbPoints limb_points(const Phi& phi, const PersonDimensions& person, Mat3x9* dp2_dphi, Mat3x9* dp3_dphi) {
  // The same model on dual numbers seeded with the nine parameters: exact Jacobians.
  using D = Dual<kPhiDim>;
  PhiT<D> seeded;
  for (int i = 0; i < kPhiDim; ++i) seeded(i) = D::variable(phi(i), i);
  const LimbGeometry<D> g = limb_geometry(seeded, person);
  LimbPoints points;
  for (int r = 0; r < 3; ++r) {
    points.p1(r) = g.p1(r).v;
    points.p2(r) = g.p2(r).v;
    points.p3(r) = g.p3(r).v;
    if (dp2_dphi != nullptr) dp2_dphi->row(r) = g.p2(r).d.transpose();
    if (dp3_dphi != nullptr) dp3_dphi->row(r) = g.p3(r).d.transpose();
  }
  return points;
}

}  // namespace moccd
