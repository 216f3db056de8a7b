// The kinematic models on trajectories they should follow exactly, on ones they cannot, and on
// motion reversals, with noise-free measurements so that every error is the model's own.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "filter_test_support.hpp"
#include "moccd/kinematic_filter.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;

namespace {

constexpr Real kDt = 0.04;  // 25 frames per second

KinematicFilter started(MotionModel model, const Phi& phi) {
  KinematicFilter filter;
  const KinematicNoise noise;
  CHECK(ok(filter.init(model, noise, phi, test::diagonal_cov(noise.measurement_sigma))));
  return filter;
}

// Steady-state gain of CP on one position parameter with the default noise: the scalar Riccati
// equation P = (P + q dt) r / (P + q dt + r), whose prediction is P_ = (q dt + sqrt((q dt)^2 +
// 4 q dt r)) / 2, and K = P_ / (P_ + r).
Real cp_steady_gain() {
  const KinematicNoise noise;
  const Real qdt = noise.cp_velocity_psd.position * kDt;
  const Real r = noise.measurement_sigma.position * noise.measurement_sigma.position;
  const Real predicted_var = (qdt + std::sqrt(qdt * qdt + 4 * qdt * r)) / 2;
  return predicted_var / (predicted_var + r);
}

// A good MOCCD fit claims 1 cm / 0.01 rad; the filter adds its floor to that.
PhiCov good_fit_cov() { return PhiCov::Identity() * 1e-4; }

Real angle_error(Real estimate, Real truth) { return wrap_angle(estimate - truth); }

}  // namespace

TEST_GROUP(KinematicTracking){};

// A constant velocity of the elbow (1 m/s) and of the hand angle beta2 (3 rad/s, crossing +/-pi
// every 2.1 s) is in the span of CV and CA: once the start-up transient has decayed, the
// estimate, its velocity and the prediction are exact to rounding.
TEST(KinematicTracking, CvAndCaFollowAConstantVelocityWithoutLag) {
  const Real speed = 1.0, spin = 3.0;
  for (MotionModel model : {MotionModel::kConstantVelocity, MotionModel::kConstantAcceleration}) {
    const Phi start = test::typical_phi();
    KinematicFilter filter = started(model, start);
    Real worst_late_error = 0;
    Real beta2_truth = start(kBeta2);
    for (int k = 1; k <= 200; ++k) {
      Phi truth = start;
      truth(kP1x) += speed * kDt * k;
      beta2_truth = wrap_angle(beta2_truth + spin * kDt);
      truth(kBeta2) = beta2_truth;
      CHECK(ok(filter.predict(kDt)));
      const Real prediction_error = std::fabs(filter.predicted_phi()(kP1x) - truth(kP1x));
      CHECK(ok(filter.update(truth)));
      if (k > 150) {
        worst_late_error = std::max({worst_late_error, prediction_error,
                                     std::fabs(filter.phi()(kP1x) - truth(kP1x)),
                                     std::fabs(angle_error(filter.phi()(kBeta2), truth(kBeta2))),
                                     std::fabs(filter.velocity()(kP1x) - speed),
                                     std::fabs(filter.velocity()(kBeta2) - spin)});
      }
    }
    CHECK_TEXT(worst_late_error < 1e-9, motion_model_name(model));
  }
}

// CP cannot represent a velocity: on a ramp its error e_n+1 = (1 - K)(e_n + v dt) settles at the
// steady-state lag e = (1 - K) v dt / K.
TEST(KinematicTracking, CpLagsOnARampByTheSteadyStateLag) {
  const Real speed = 1.0;
  const Phi start = test::typical_phi();
  KinematicFilter filter = started(MotionModel::kConstantPosition, start);
  Real lag = 0;
  for (int k = 1; k <= 100; ++k) {
    Phi truth = start;
    truth(kP1x) += speed * kDt * k;
    CHECK(ok(filter.predict(kDt)));
    CHECK(ok(filter.update(truth)));
    lag = truth(kP1x) - filter.phi()(kP1x);
  }
  const Real gain = cp_steady_gain();
  DOUBLES_EQUAL((1 - gain) * speed * kDt / gain, lag, 1e-9);
  CHECK(lag > 0.015);  // 1.6 cm behind an elbow moving at 1 m/s
}

// A constant acceleration (2 m/s^2 from -2 m/s: the elbow stops and comes back) is in the span of
// CA only. CA converges to zero error. CV settles at a constant lag, the steady state of its
// error recursion e = (I - K H)(F e + g), g = [a dt^2 / 2, a dt], with the gain K of its own
// steady-state covariance. CP falls behind in proportion to the speed, without bound.
TEST(KinematicTracking, OnlyCaFollowsAConstantAccelerationWithoutLag) {
  const Real v0 = -2.0, accel = 2.0;
  const Phi start = test::typical_phi();
  KinematicFilter ca = started(MotionModel::kConstantAcceleration, start);
  KinematicFilter cv = started(MotionModel::kConstantVelocity, start);
  KinematicFilter cp = started(MotionModel::kConstantPosition, start);
  Real ca_error = 0, cv_error = 0, cp_error_at_2s = 0, cp_error_at_4s = 0;
  Eigen::Matrix2d cv_predicted_cov;
  for (int k = 1; k <= 100; ++k) {
    const Real t = kDt * k;
    Phi truth = start;
    truth(kP1x) += v0 * t + accel * t * t / 2;
    for (KinematicFilter* f : {&ca, &cv, &cp}) {
      CHECK(ok(f->predict(kDt)));
      if (f == &cv) {
        cv_predicted_cov << cv.state_cov()(0, 0), cv.state_cov()(0, kPhiDim),
            cv.state_cov()(kPhiDim, 0), cv.state_cov()(kPhiDim, kPhiDim);
      }
      CHECK(ok(f->update(truth)));
    }
    ca_error = truth(kP1x) - ca.phi()(kP1x);
    cv_error = truth(kP1x) - cv.phi()(kP1x);
    if (k == 50) cp_error_at_2s = truth(kP1x) - cp.phi()(kP1x);
    if (k == 100) cp_error_at_4s = truth(kP1x) - cp.phi()(kP1x);
  }
  CHECK(std::fabs(ca_error) < 1e-9);
  DOUBLES_EQUAL(accel, ca.acceleration()(kP1x), 1e-6);

  const KinematicNoise noise;
  const Real r = noise.measurement_sigma.position * noise.measurement_sigma.position;
  const Eigen::Vector2d gain = cv_predicted_cov.col(0) / (cv_predicted_cov(0, 0) + r);
  Eigen::Matrix2d f;
  f << 1, kDt, 0, 1;
  Eigen::Matrix2d i_kh = Eigen::Matrix2d::Identity();
  i_kh.col(0) -= gain;
  const Eigen::Vector2d g(accel * kDt * kDt / 2, accel * kDt);
  const Eigen::Vector2d steady_error =
      (Eigen::Matrix2d::Identity() - i_kh * f).partialPivLu().solve(i_kh * g);
  DOUBLES_EQUAL(steady_error(0), cv_error, 1e-9);
  CHECK(cv_error > 1e-3);  // millimetres behind, for good
  // CP's lag follows the speed: e_n = (1 - K) dt / K * v_n + const, so from 2 m/s at 2 s to
  // 6 m/s at 4 s it grows by (1 - K) dt / K * 4 m/s.
  const Real cp_gain = cp_steady_gain();
  DOUBLES_EQUAL((1 - cp_gain) * kDt / cp_gain * accel * 2.0, cp_error_at_4s - cp_error_at_2s, 1e-9);
  CHECK(cp_error_at_4s > 0.05);
}

// A sharp reversal: beta2 turns at 3 rad/s every 12 frames (a triangle wave), measured as a good
// MOCCD fit would. Per model: CP never passes a turning point but lags by its steady lag
// throughout; CV, exact on the straight parts, predicts one frame's travel past each corner
// (3 rad/s * 0.04 s = 0.12 rad) and is back within 0.02 rad two frames later; CA also overshoots
// at the corner and then swings to the other side (a third-order response to a velocity step).
// The bank's point (paper, section 4.3): at every frame one of the three predictions is within
// CP's lag, while CV or CA alone is more than 0.2 rad off right after a corner.
TEST(KinematicTracking, SharpReversalCpNeverOvershootsAndTheBankCoversTheCorner) {
  const Real spin = 3.0;
  const int leg = 12;
  const Phi start = test::typical_phi();
  KinematicFilter filters[3] = {started(MotionModel::kConstantPosition, start),
                                started(MotionModel::kConstantVelocity, start),
                                started(MotionModel::kConstantAcceleration, start)};
  Real truth = start(kBeta2), truth_max = truth, truth_min = truth;
  Real cp_pred_max = -kPi, cp_pred_min = kPi, cp_lag = 0;
  Real worst_bank_error = 0, worst_cv_error = 0, worst_ca_error = 0;
  Real cv_corner_overshoot = 0, cv_late_error = 0, ca_swing_back = 0;
  for (int k = 1; k <= 8 * leg; ++k) {
    const bool rising = ((k - 1) / leg) % 2 == 0;
    truth += (rising ? spin : -spin) * kDt;
    const int frames_since_corner = (k - 1) % leg;
    Real error[3];
    for (int m = 0; m < 3; ++m) {
      CHECK(ok(filters[m].predict(kDt)));
      error[m] = filters[m].predicted_phi()(kBeta2) - truth;
      Phi z = start;
      z(kBeta2) = truth;
      CHECK(ok(filters[m].update(z, good_fit_cov())));
    }
    if (k <= 2 * leg) continue;  // start-up transient
    truth_max = std::max(truth_max, truth);
    truth_min = std::min(truth_min, truth);
    cp_pred_max = std::max(cp_pred_max, filters[0].predicted_phi()(kBeta2));
    cp_pred_min = std::min(cp_pred_min, filters[0].predicted_phi()(kBeta2));
    if (frames_since_corner == leg - 1) cp_lag = std::fabs(error[0]);
    worst_bank_error = std::max(
        worst_bank_error, std::min({std::fabs(error[0]), std::fabs(error[1]), std::fabs(error[2])}));
    worst_cv_error = std::max(worst_cv_error, std::fabs(error[1]));
    worst_ca_error = std::max(worst_ca_error, std::fabs(error[2]));
    if (frames_since_corner == 0) {
      // The first frame after a corner: the overshoot past the turning point (truth - travel).
      const Real turning_point = rising ? truth - spin * kDt : truth + spin * kDt;
      const Real past = filters[1].predicted_phi()(kBeta2) - turning_point;
      cv_corner_overshoot = std::max(cv_corner_overshoot, rising ? -past : past);
    }
    if (frames_since_corner >= 2) cv_late_error = std::max(cv_late_error, std::fabs(error[1]));
    // CA's error opposite to the corner's direction after the corner.
    if (frames_since_corner >= 2) {
      ca_swing_back = std::max(ca_swing_back, rising ? error[2] : -error[2]);
    }
  }
  CHECK(cp_pred_max <= truth_max + 1e-12);
  CHECK(cp_pred_min >= truth_min - 1e-12);
  CHECK(cp_lag > 0.1);
  DOUBLES_EQUAL(spin * kDt, cv_corner_overshoot, 0.01 * spin * kDt);
  CHECK(cv_late_error < 0.02);
  CHECK(ca_swing_back > 0.08);
  CHECK(worst_cv_error > 0.2);
  CHECK(worst_ca_error > 0.2);
  CHECK(worst_bank_error <= cp_lag + 1e-9);
}

// A smooth reversal, screw-like: beta2 = 0.5 rad sin(2 pi t / 1 s), up to 3.1 rad/s and
// 20 rad/s^2. CP's prediction never passes the turning points (it only averages measurements);
// CV's overshoots them, carrying the old velocity past the turn; CA, which models the
// deceleration into the turn, overshoots by less than half as much and stays closer to the truth
// throughout. CP lags most.
TEST(KinematicTracking, SmoothReversalCaOvershootsLessThanCvAndCpNotAtAll) {
  const Real amplitude = 0.5, frequency = 1.0;
  const Phi start = test::typical_phi();
  KinematicFilter filters[3] = {started(MotionModel::kConstantPosition, start),
                                started(MotionModel::kConstantVelocity, start),
                                started(MotionModel::kConstantAcceleration, start)};
  Real overshoot[3] = {-1, -1, -1};
  Real worst_error[3] = {0, 0, 0};
  for (int k = 1; k <= 200; ++k) {
    const Real truth = amplitude * std::sin(2 * kPi * frequency * kDt * k);
    for (int m = 0; m < 3; ++m) {
      CHECK(ok(filters[m].predict(kDt)));
      const Real predicted = filters[m].predicted_phi()(kBeta2);
      if (k > 50) {  // after two periods
        overshoot[m] = std::max(overshoot[m], std::fabs(predicted) - amplitude);
        worst_error[m] = std::max(worst_error[m], std::fabs(predicted - truth));
      }
      Phi z = start;
      z(kBeta2) = truth;
      CHECK(ok(filters[m].update(z, good_fit_cov())));
    }
  }
  const int cp = 0, cv = 1, ca = 2;
  CHECK(overshoot[cp] <= 1e-12);
  CHECK(overshoot[cv] > 0.03);
  CHECK(overshoot[ca] < 0.6 * overshoot[cv]);
  CHECK(worst_error[ca] < 0.8 * worst_error[cv]);
  CHECK(worst_error[cp] > 2 * worst_error[cv]);
}
