#include "moccd/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "moccd/angles.hpp"

namespace moccd {
namespace {

// Whether some camera that delivered an image sees the hand of phi at an angle whose sine exceeds
// min_sine from its line of sight to the wrist (TrackerConfig::min_hand_view_angle).
bool hand_seen_from_the_side(const Phi& phi, const PersonDimensions& person, const Rig& rig,
                             const ImageView images[], Real min_sine) {
  if (!(min_sine > 0)) return true;
  const LimbGeometry<Real> g = limb_geometry<Real>(phi, person);
  for (int c = 0; c < rig.camera_count; ++c) {
    if (!images[c].valid()) continue;
    const Vec3 view = g.p2 - rig.cameras[c].center_world();
    const Real view_length = view.norm();
    // The hand axis is a unit vector: |view x axis| / |view| is the sine of the angle between them.
    if (view_length > 0 && view.cross(g.hand_axis).norm() > min_sine * view_length) return true;
  }
  return false;
}

}  // namespace

Status Tracker::init(const TrackerConfig& config, const Rig& rig, const PersonDimensions& person,
                     const Phi& initial_pose, Message& error) {
  if (config.model_count < 1 || config.model_count > capacity::kMaxFilters) {
    error.set("tracker: %d filters, the bank holds 1 to %d", config.model_count,
              capacity::kMaxFilters);
    return Status::kInvalidArgument;
  }
  for (int i = 0; i < config.model_count; ++i) {
    for (int j = 0; j < i; ++j) {
      if (config.models[i] == config.models[j]) {
        error.set("tracker: motion model %s appears twice in the bank",
                  motion_model_name(config.models[i]));
        return Status::kInvalidArgument;
      }
    }
  }
  if (rig.camera_count < 1 || rig.camera_count > capacity::kMaxCameras) {
    error.set("tracker: rig has %d cameras, capacity is 1 to %d", rig.camera_count,
              capacity::kMaxCameras);
    return Status::kInvalidArgument;
  }
  if (!initial_pose.allFinite() || !(person.forearm_length > 0) || !(person.hand_length > 0)) {
    error.set("tracker: the initial pose and the person's lengths must be finite and positive");
    return Status::kInvalidArgument;
  }
  if (!std::isfinite(config.prior_frame_interval) || config.prior_frame_interval < 0) {
    error.set("tracker: prior_frame_interval must be 0 (a constant prior) or a frame interval in seconds");
    return Status::kInvalidArgument;
  }
  if (!(config.prior_sigma.minCoeff() > 0) || !(config.initial_sigma.minCoeff() > 0) ||
      !config.prior_sigma.allFinite() || !config.initial_sigma.allFinite()) {
    error.set("tracker: prior_sigma and initial_sigma must be positive and finite");
    return Status::kInvalidArgument;
  }
  if (!(config.degraded_confirmation <= config.tracking_confirmation) || config.coast_frames < 0 ||
      !(config.nominal_frame_interval > 0) || !(config.max_weak_seconds >= 0) ||
      !std::isfinite(config.max_weak_seconds) || !(config.min_hand_view_angle >= 0) ||
      !(config.min_hand_view_angle < kPi / 2)) {
    error.set("tracker: confirmation thresholds, coast_frames, max_weak_seconds, min_hand_view_angle "
              "(0 to pi/2) or the frame interval are invalid");
    return Status::kInvalidArgument;
  }
  const Status noise = validate_kinematic_noise(config.noise);
  if (!ok(noise)) {
    error.set("tracker: kinematic noise parameters are invalid");
    return noise;
  }
  config_ = config;
  rig_ = rig;
  enabled_cameras_ = 0;
  for (int c = 0; c < rig.camera_count; ++c) enabled_cameras_ += (config.camera_mask >> c) & 1u;
  if (enabled_cameras_ == 0) {
    error.set("tracker: camera_mask enables none of the rig's %d cameras", rig.camera_count);
    return Status::kInvalidArgument;
  }
  person_ = person;
  initial_pose_ = initial_pose;
  wrap_phi_angles(initial_pose_);
  initial_cov_ = config.initial_sigma.cwiseProduct(config.initial_sigma).asDiagonal();
  for (int i = 0; i < config.model_count; ++i) {
    const Status s = moccd_[i].configure(config.moccd, person, error);
    if (!ok(s)) return s;
    const Status f = filters_[i].init(config.models[i], config.noise, initial_pose_, initial_cov_);
    if (!ok(f)) {
      error.set("tracker: filter %s refused the initial pose", motion_model_name(config.models[i]));
      return f;
    }
  }
  have_last_good_ = false;
  have_timestamp_ = false;
  bad_frames_ = 0;
  // Off: as if the last strong fit were long ago, so a weak fit is valid only after a strong one.
  weak_seconds_ = config.weak_valid_at_start ? 0 : std::numeric_limits<Real>::infinity();
  min_hand_view_sine_ = std::sin(config.min_hand_view_angle);
  reinitialise(initial_pose_);
  return Status::kOk;
}

void Tracker::reinitialise(const Phi& pose) {
  for (int i = 0; i < config_.model_count; ++i) filters_[i].reset(pose, initial_cov_);
  fresh_start_ = true;
}

Phi prior_sigma_at(const Phi& prior_sigma, Real prior_frame_interval, Real dt) {
  if (!(prior_frame_interval > 0) || !(dt < prior_frame_interval)) return prior_sigma;
  const Real ratio = dt / prior_frame_interval;
  Phi sigma = prior_sigma;
  sigma.head<kR1>() *= ratio * ratio;  // p1 and the four angles, before the radii, which keep theirs
  return sigma;
}

void Tracker::predict(std::uint64_t timestamp_ns) {
  Real dt = config_.nominal_frame_interval;
  if (have_timestamp_ && timestamp_ns > last_timestamp_ns_) {
    dt = static_cast<Real>(timestamp_ns - last_timestamp_ns_) * 1e-9;
  }
  dt = std::min(dt, config_.noise.max_interval_s);
  frame_interval_ = dt;
  last_timestamp_ns_ = timestamp_ns;
  have_timestamp_ = true;
  const Phi prior_sigma = prior_sigma_at(config_.prior_sigma, config_.prior_frame_interval, dt);
  const PhiCov prior_cov = prior_sigma.cwiseProduct(prior_sigma).asDiagonal();
  for (int i = 0; i < config_.model_count; ++i) {
    if (fresh_start_) {
      // No motion is known yet: every instance starts from the pose itself, with a wide prior.
      start_[i] = filters_[i].phi();
      start_cov_[i] = initial_cov_;
      continue;
    }
    if (!ok(filters_[i].predict(dt))) filters_[i].reset(filters_[i].phi(), initial_cov_);
    start_[i] = filters_[i].predicted_phi();
    start_cov_[i] = prior_cov;
  }
}

void Tracker::enabled_only(const ImageView images[], ImageView enabled[]) const {
  for (int c = 0; c < rig_.camera_count; ++c) {
    enabled[c] = (config_.camera_mask >> c) & 1u ? images[c] : ImageView{};
  }
}

void Tracker::measure(int instance, const ImageView images[]) {
  ImageView enabled[capacity::kMaxCameras];
  enabled_only(images, enabled);
  moccd_[instance].fit(rig_, enabled, start_[instance], start_cov_[instance]);
}

Status Tracker::conclude(std::uint64_t frame_index, std::uint64_t timestamp_ns,
                         const ImageView images[], TrackOutput& out) {
  out = TrackOutput{};
  out.frame_index = frame_index;
  out.timestamp_ns = timestamp_ns;
  ImageView enabled[capacity::kMaxCameras];
  enabled_only(images, enabled);
  for (int c = 0; c < rig_.camera_count; ++c) {
    if (enabled[c].valid()) out.camera_mask = static_cast<std::uint8_t>(out.camera_mask | (1u << c));
  }

  // Criterion (ii), closeness to the prediction, is measured under the one covariance every
  // instance shares this frame (the prior), so that no filter wins by being more uncertain.
  WtaCandidate candidates[capacity::kMaxFilters];
  Real distances[capacity::kMaxFilters];
  for (int i = 0; i < config_.model_count; ++i) {
    const MoccdResult& r = moccd_[i].result();
    const Phi delta = phi_difference(r.mean, start_[i]);
    const Eigen::LDLT<PhiCov> factor(start_cov_[i]);
    distances[i] = std::sqrt(std::max<Real>(0, delta.dot(factor.solve(delta))));
    candidates[i] = WtaCandidate{r.usable(), r.confirmation, distances[i], r.separation};
  }
  const WtaDecision decision = winner_takes_all(candidates, config_.model_count, config_.wta);
  out.rule = decision.rule;
  out.winner = decision.winner;

  const MoccdResult& reported = moccd_[decision.winner >= 0 ? decision.winner : 0].result();
  out.failure = reported.failure;
  out.confirmation = reported.confirmation;
  out.separation = reported.separation;
  out.iterations = reported.iterations;
  out.converged = reported.converged;
  out.cameras_used = static_cast<std::uint8_t>(reported.cameras_used);
  if (decision.winner >= 0) {
    out.winner_model = config_.models[decision.winner];
    out.prediction_distance = distances[decision.winner];
  }

  // degraded_confirmation <= tracking_confirmation (init checks it), so a strong fit is acceptable.
  const bool usable = decision.winner >= 0 && reported.usable();
  const bool acceptable = usable && reported.confirmation >= config_.degraded_confirmation;
  // A hand seen end-on hides the fingertip: such a fit is not strong, and not valid even as a weak
  // fit shortly after a strong one.
  const bool hand_seen =
      hand_seen_from_the_side(reported.mean, person_, rig_, enabled, min_hand_view_sine_);
  const bool strong = usable && reported.confirmation >= config_.tracking_confirmation && hand_seen;
  const bool confirmed = strong && reported.cameras_used == enabled_cameras_;
  weak_seconds_ = strong ? 0 : weak_seconds_ + frame_interval_;
  const bool unvouched =
      acceptable && (!hand_seen || (!strong && weak_seconds_ > config_.max_weak_seconds));

  if (acceptable) {
    // A weak fit held too long, or one with the hand end-on, still moves the filters (it is the
    // best the images say), but nothing vouches for it, so it is not reported valid.
    for (int i = 0; i < config_.model_count; ++i) {
      if (!ok(filters_[i].update(reported.mean, reported.cov))) {
        filters_[i].reset(reported.mean, initial_cov_);
      }
    }
    fresh_start_ = false;
    bad_frames_ = 0;
    // The pose the filters follow, weak fits past the limit included: restarting from the last
    // strong fit instead changed the recognition by chance and gained nothing (docs/moccd.md).
    last_good_ = reported.mean;
    have_last_good_ = true;
    out.state = unvouched ? TrackState::kLost
                : confirmed ? TrackState::kTracking
                            : TrackState::kDegraded;
    out.pose_valid = !unvouched;
    fill_pose(reported.mean, reported.cov, person_, out);
  } else {
    // No acceptable fit: lost at once, no valid pose. The filters coast on their predictions for a
    // few frames (a fast motion may have outrun one frame), then the bank starts over.
    ++bad_frames_;
    out.state = TrackState::kLost;
    out.pose_valid = false;
    fill_pose(decision.winner >= 0 ? reported.mean : start_[0],
              decision.winner >= 0 ? reported.cov : start_cov_[0], person_, out);
    if (bad_frames_ > static_cast<std::uint32_t>(config_.coast_frames)) {
      const bool from_last = config_.reinitialisation == Reinitialisation::kLastGood && have_last_good_;
      reinitialise(from_last ? last_good_ : initial_pose_);
    }
  }
  out.bad_frames = bad_frames_;
  return Status::kOk;
}

Status Tracker::step(std::uint64_t frame_index, std::uint64_t timestamp_ns,
                     const ImageView images[], TrackOutput& out) {
  predict(timestamp_ns);
  for (int i = 0; i < config_.model_count; ++i) measure(i, images);
  return conclude(frame_index, timestamp_ns, images, out);
}

}  // namespace moccd
