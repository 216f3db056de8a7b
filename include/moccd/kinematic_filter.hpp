// Kalman filters over the limb parameters phi for the three kinematic models of the paper
// (section 4.3): constant position (CP), constant velocity (CV) and constant acceleration (CA).
// Each MOCCD instance of the bank starts from the prediction of its own filter; all filters are
// then updated with the one winning measurement (section 4.2).
//
// State: phi and its derivatives, stacked as blocks of the nine parameters,
//   CP: [phi]                          9
//   CV: [phi, dphi/dt]                18
//   CA: [phi, dphi/dt, d2phi/dt2]     27
// in m, rad, m/s, rad/s, m/s^2 and rad/s^2. The measurement is phi itself (H = [I 0 0]).
//
// Process noise: the continuous white-noise models of Bar-Shalom, Li and Kirubarajan, "Estimation
// with Applications to Tracking and Navigation" (2001), section 6.2: white noise of spectral
// density q drives the highest derivative (velocity for CP, acceleration for CV, jerk for CA), and
// the model is discretised exactly over the frame interval dt. The derivative it drives changes
// over one frame by a standard deviation of sqrt(q dt), which is how the defaults are chosen:
// q = (change per second of that derivative)^2 * (nominal frame interval).
//
// Numerics: the innovation covariance is factorised (LLT, whose failure is the positive-definite
// test) and solved against, never inverted; covariances are updated in Joseph form, symmetrised,
// and checked (finite, positive diagonal, LLT succeeds) before they replace the previous ones.
// Every call either succeeds or returns a Status and leaves the filter exactly as it was.
//
// Angles (alpha1, beta1, alpha2, beta2): kept wrapped to (-pi, pi] in the state, and the innovation
// is wrapped too, so a measurement of pi - 0.01 against a state of -pi + 0.01 is an innovation of
// -0.02. (The rates of the angles are not wrapped: they are rates.)
//
// Fixed-size storage; no call allocates.
#pragma once

#include "moccd/angles.hpp"
#include "moccd/capacity.hpp"
#include "moccd/status.hpp"
#include "moccd/types.hpp"

namespace moccd {

enum class MotionModel : int { kConstantPosition = 0, kConstantVelocity = 1, kConstantAcceleration = 2 };

// "cp", "cv", "ca".
const char* motion_model_name(MotionModel m);
// The highest derivative of phi the model carries: 0, 1 or 2.
int motion_model_order(MotionModel m);
// 9 * (order + 1).
int motion_model_state_dim(MotionModel m);

// One value per group of phi's parameters: the elbow position p1 (x, y, z), the four direction
// angles, the two radii. Units follow the group (m or rad, per second to the power of the field).
struct PhiGroups {
  Real position;
  Real angle;
  Real radius;
};

// The group values spread over the nine parameters of phi.
Phi per_parameter(const PhiGroups& groups);

// The motion the defaults are derived from: a person's forearm next to the robot, filmed at
// 15-30 frames per second.
namespace kinematic_defaults {
// 25 frames per second, the middle of the cameras' range; dt of the actual frames is used at run time.
inline constexpr Real kFrameInterval = 1.0 / 25.0;  // s
// A reaching or screw-tightening motion turns round (speed v to -v) in about a quarter second, so
// acceleration ~ 2 v / T and jerk ~ 2 acceleration / T.
inline constexpr Real kReversalTime = 0.25;  // s
// Typical fast rates: the elbow moves at up to about 1 m/s; the forearm and the hand rotate at a
// few rad/s; the fitted radii (constant on the person, but the cone model's best fit shifts with
// pose and clothing) drift by about 2 cm in a second.
inline constexpr PhiGroups kRate{1.0, 3.0, 0.02};  // m/s, rad/s, m/s
inline constexpr PhiGroups kAcceleration{2.0 * kRate.position / kReversalTime,  // 8 m/s^2
                                         2.0 * kRate.angle / kReversalTime,     // 24 rad/s^2
                                         2.0 * kRate.radius / kReversalTime};   // 0.16 m/s^2
inline constexpr PhiGroups kJerk{2.0 * kAcceleration.position / kReversalTime,  // 64 m/s^3
                                 2.0 * kAcceleration.angle / kReversalTime,     // 192 rad/s^3
                                 2.0 * kAcceleration.radius / kReversalTime};   // 1.28 m/s^3
// Spectral density of white noise that changes a derivative by `rate_of_change * dt` per frame.
constexpr PhiGroups spectral_density(const PhiGroups& rate_of_change, Real dt) {
  return {rate_of_change.position * rate_of_change.position * dt,
          rate_of_change.angle * rate_of_change.angle * dt,
          rate_of_change.radius * rate_of_change.radius * dt};
}
// The slowest frame rate the defaults are meant for (15 to 30 fps, above): where a prediction one
// frame ahead is off the most.
inline constexpr Real kSlowestFrameInterval = 1.0 / 15.0;  // s
// How far the limb may lie from a velocity model's prediction one frame ahead: a dt^2 / 2 when it
// accelerates as in a reversal (kAcceleration), 1.8 cm and 0.053 rad at the slowest rate. The
// radii do not move with the limb; their best fit shifts with pose and clothing, by some 6 mm.
inline constexpr PhiGroups kPredictionSpread{
    0.5 * kAcceleration.position * kSlowestFrameInterval * kSlowestFrameInterval,
    0.5 * kAcceleration.angle * kSlowestFrameInterval * kSlowestFrameInterval, 0.006};
}  // namespace kinematic_defaults

struct KinematicNoise {
  // Process noise: spectral densities of the white noise driving the highest derivative of each
  // model. CP: the position itself wanders by about the distance covered in one frame at a typical
  // fast rate [m^2/s, rad^2/s, m^2/s]. CV: the velocity changes as in a reversal
  // [m^2/s^3, rad^2/s^3, m^2/s^3]. CA: the acceleration changes as in a reversal [m^2/s^5, ...].
  PhiGroups cp_velocity_psd =
      kinematic_defaults::spectral_density(kinematic_defaults::kRate, kinematic_defaults::kFrameInterval);
  PhiGroups cv_acceleration_psd =
      kinematic_defaults::spectral_density(kinematic_defaults::kAcceleration, kinematic_defaults::kFrameInterval);
  PhiGroups ca_jerk_psd =
      kinematic_defaults::spectral_density(kinematic_defaults::kJerk, kinematic_defaults::kFrameInterval);

  // Measurement noise for update() without a covariance [m, rad, m]. The paper's three-filter
  // system reaches mean errors of 3-6 cm on p1, p2, p3 ("good" sequences); 3 cm at the elbow and
  // 3 cm over a 0.25-0.3 m forearm (about 0.1 rad) are that accuracy. Radii: 1 cm, a fifth of a
  // forearm's radius, as the contour constrains them less than the axis.
  PhiGroups measurement_sigma{0.03, 0.1, 0.01};

  // How the MOCCD's covariance is used, R = D S D + diag(floor^2), with S the MOCCD's covariance:
  // S is the fit's own estimate of its uncertainty (the contracted inverse Hessian), which treats
  // every pixel as independent and cannot see the error of the model itself (cones for a real arm),
  // so it is overconfident on good fits. The floor is added, not maxed, because the model error is
  // independent of the fit's statistical error, so the variances add; it keeps one overconfident
  // fit from freezing the filter. Floor: a pixel at 1.5 m with VGA cameras is about 2 mm, and the
  // cones cannot describe a forearm to better than a few mm: 5 mm for p1, 0.02 rad (5 mm over a
  // forearm) for the angles, 3 mm for the radii.
  PhiGroups moccd_floor_sigma{0.005, 0.02, 0.003};
  // Ceiling: D scales rows and columns (keeping the correlations) so that no variance of R exceeds
  // ceiling^2. A fit that is less certain than this carries nothing the prediction lacks, and
  // astronomically large variances would only wreck the conditioning of the innovation covariance.
  // 0.5 m for p1 (a good part of the working volume), 1.5 rad for the angles (nearly a right angle),
  // 0.05 m for the radii (the size of the radii themselves).
  PhiGroups moccd_ceiling_sigma{0.5, 1.5, 0.05};

  // Uncertainty of the derivatives at init() and reset(), where they are set to zero: the limb may
  // be moving at a typical fast rate [m/s, rad/s, m/s] and accelerating as in a reversal
  // [m/s^2, rad/s^2, m/s^2] when tracking starts or resumes.
  PhiGroups initial_velocity_sigma = kinematic_defaults::kRate;
  PhiGroups initial_acceleration_sigma = kinematic_defaults::kAcceleration;

  // Longest time step predict() accepts [s]. Over half a second (7 frames at 15 fps) a forearm at
  // 1 m/s moves 0.5 m, far outside the convergence radius of the MOCCD (a few cm): re-initialise
  // with reset() instead of predicting that far.
  Real max_interval_s = 0.5;
};

// init(), reset(), update() and the default KinematicNoise check their inputs with this.
Status validate_kinematic_noise(const KinematicNoise& noise);

using KinematicState = Eigen::Matrix<Real, capacity::kMaxStateDim, 1>;
using KinematicCov = Eigen::Matrix<Real, capacity::kMaxStateDim, capacity::kMaxStateDim>;

class KinematicFilter {
 public:
  // Starts the filter at phi with covariance initial_cov (symmetric, positive definite); the
  // derivatives start at zero with the noise's initial sigmas, uncorrelated with phi.
  Status init(MotionModel model, const KinematicNoise& noise, const Phi& initial_phi,
              const PhiCov& initial_cov);

  // Time update over dt_s seconds (0 < dt_s <= max_interval_s) from the latest estimate: the
  // posterior of the last update(), or the last prediction when frames passed without one.
  Status predict(Real dt_s);

  // Measurement update with the winning measurement and the MOCCD's covariance of it (symmetric,
  // positive definite; conditioned as documented in KinematicNoise before use).
  Status update(const Phi& measured, const PhiCov& measurement_cov);
  // The same with the fixed measurement noise of KinematicNoise::measurement_sigma.
  Status update(const Phi& measured);

  // After predict(): the start and the prior of the MOCCD (init() and reset() set them too).
  Phi predicted_phi() const;
  PhiCov predicted_cov() const;
  // After update() (or init(), reset()): the filtered estimate.
  Phi phi() const;
  PhiCov cov() const;
  // The filtered derivatives after update(); zero where the model does not carry them.
  Phi velocity() const;
  Phi acceleration() const;

  // The latest estimate over the whole state, the prediction or the posterior, whichever came
  // last; only the top-left state_dim() entries are used, the rest are zero.
  const KinematicState& state() const { return x_; }
  const KinematicCov& state_cov() const { return p_; }

  // Criterion (ii) of Winner-Takes-All: the Mahalanobis distance sqrt(e^T P^-1 e) of a measurement
  // from the prediction, e = measured - predicted phi (angles wrapped), P the prediction's phi
  // covariance. The measurement's own covariance is deliberately left out: a fit must not look
  // closer by claiming to be less certain.
  Status prediction_distance(const Phi& measured, Real* distance) const;

  // Normalised innovation squared y^T S^-1 y of the last update (chi-square with 9 degrees of
  // freedom when the filter is consistent); 0 before the first update.
  Real last_nis() const { return last_nis_; }

  MotionModel model() const { return model_; }
  int state_dim() const { return motion_model_state_dim(model_); }
  bool initialised() const { return initialised_; }
  const KinematicNoise& noise() const { return noise_; }

  // Re-initialisation after loss: phi and cov as given, velocity and acceleration zero with the
  // initial sigmas (as init(), keeping the model and the noise).
  Status reset(const Phi& phi, const PhiCov& cov);

 private:
  Status condition_measurement_cov(const PhiCov& moccd_cov, PhiCov* r) const;
  Status update_with_r(const Phi& measured, const PhiCov& r);

  MotionModel model_ = MotionModel::kConstantVelocity;
  KinematicNoise noise_;
  bool initialised_ = false;
  // The latest estimate (prediction or posterior), which predict() and update() start from. Only
  // the top-left state_dim() entries are used; the rest stay zero.
  KinematicState x_ = KinematicState::Zero();
  KinematicCov p_ = KinematicCov::Zero();
  // Snapshots for the accessors.
  KinematicState predicted_x_ = KinematicState::Zero();
  PhiCov predicted_cov_ = PhiCov::Zero();
  KinematicState posterior_x_ = KinematicState::Zero();
  PhiCov posterior_cov_ = PhiCov::Zero();
  Real last_nis_ = 0;
};

}  // namespace moccd
