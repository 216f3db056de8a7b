#include "moccd/track_output.hpp"

namespace moccd {

const char* track_state_name(TrackState state) {
  switch (state) {
    case TrackState::kTracking: return "tracking";
    case TrackState::kDegraded: return "degraded";
    case TrackState::kLost: return "lost";
  }
  return "unknown";
}

void fill_pose(const Phi& phi, const PhiCov& cov, const PersonDimensions& person, TrackOutput& out) {
  out.phi = phi;
  out.phi_cov = cov;
  Mat3x9 jacobians[3];
  jacobians[0].setZero();
  jacobians[0].leftCols<3>().setIdentity();  // p1 is part of phi
  out.points = limb_points(phi, person, &jacobians[1], &jacobians[2]);
  for (int p = 0; p < 3; ++p) out.point_cov[p] = jacobians[p] * cov * jacobians[p].transpose();
}

}  // namespace moccd
