// What the tracker says about one frame. This is what the daemon publishes to the robot cell, so
// every field has one meaning and `pose_valid` is the only thing a consumer needs to trust a pose.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/kinematic_filter.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/moccd.hpp"
#include "moccd/types.hpp"
#include "moccd/winner_takes_all.hpp"

namespace moccd {

enum class TrackState : std::uint8_t {
  kTracking = 0,  // a confirmed fit in every enabled camera
  kDegraded = 1,  // a usable but weak fit, or a camera missing: the pose is valid, with less margin
  kLost = 2,      // no usable fit, or weak fits for longer than allowed: no valid pose
};
const char* track_state_name(TrackState state);

struct TrackOutput {
  std::uint64_t frame_index = 0;
  std::uint64_t timestamp_ns = 0;  // capture time of the frame set
  TrackState state = TrackState::kLost;
  bool pose_valid = false;  // false whenever state is kLost

  Phi phi = Phi::Zero();          // the winning measurement (the filters' input)
  // The fit's own covariance: it ignores the model's error and is no error bound (measured errors
  // are a median 7 to 12 of its sigmas, docs/pose-stream.md).
  PhiCov phi_cov = PhiCov::Zero();
  LimbPoints points{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Mat3 point_cov[3] = {Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};  // p1, p2, p3

  int winner = -1;  // index into the bank, -1 when no fit was usable
  MotionModel winner_model = MotionModel::kConstantPosition;
  WtaRule rule = WtaRule::kNoUsable;
  Real confirmation = 0;
  Real separation = 0;
  Real prediction_distance = 0;
  int iterations = 0;
  bool converged = false;
  FitFailure failure = FitFailure::kNone;  // of the winner, or of the first filter when none won
  std::uint8_t camera_mask = 0;            // cameras that delivered an image this frame
  std::uint8_t cameras_used = 0;           // cameras the winning fit used
  std::uint32_t bad_frames = 0;            // consecutive frames without an acceptable fit; a weak
                                           // fit lost past max_weak_seconds is not one of them
};

// Sets out's pose: phi with its covariance, and the three points with theirs (propagated through
// the limb model's Jacobians).
void fill_pose(const Phi& phi, const PhiCov& cov, const PersonDimensions& person, TrackOutput& out);

}  // namespace moccd
