#include "moccd/limb_model.hpp"

namespace moccd {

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
