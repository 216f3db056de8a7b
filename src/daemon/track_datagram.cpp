#include "daemon/track_datagram.hpp"

#include <algorithm>

namespace moccd {
namespace daemon {

void to_datagram(const TrackOutput& out, PoseDatagram& pose) {
  pose.frame_index = out.frame_index;
  pose.capture_ns = out.timestamp_ns;
  pose.state = static_cast<std::uint8_t>(out.state);
  pose.pose_valid = out.pose_valid && out.state != TrackState::kLost;
  pose.camera_mask = out.camera_mask;
  pose.cameras_used = out.cameras_used;
  pose.winner = static_cast<std::int8_t>(out.winner);
  pose.winner_model = static_cast<std::uint8_t>(out.winner_model);
  pose.wta_rule = static_cast<std::uint8_t>(out.rule);
  pose.converged = out.converged;
  pose.alert = static_cast<std::uint8_t>(StreamAlert::kNone);
  pose.fit_failure = static_cast<std::uint8_t>(out.failure);
  pose.iterations = static_cast<std::uint16_t>(std::clamp(out.iterations, 0, 0xFFFF));
  pose.bad_frames = out.bad_frames;
  const Vec3* points[3] = {&out.points.p1, &out.points.p2, &out.points.p3};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) pose.points[i][j] = (*points[i])[j];
    const Mat3& c = out.point_cov[i];
    const double upper[6] = {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)};
    for (int j = 0; j < 6; ++j) pose.point_cov[i][j] = upper[j];
  }
  for (int i = 0; i < kPhiDim; ++i) {
    pose.phi[i] = out.phi[i];
    pose.phi_var[i] = out.phi_cov(i, i);
  }
  pose.confirmation = out.confirmation;
  pose.separation = out.separation;
  pose.prediction_distance = out.prediction_distance;
}

}  // namespace daemon
}  // namespace moccd
