// Statistical consistency (Bar-Shalom, Li, Kirubarajan 2001, section 5.4): trajectories drawn from
// each model itself, with its own process and measurement noise, must give a normalised estimation
// error squared (NEES) e^T P^-1 e that averages to the state dimension, and a normalised innovation
// squared (NIS) that averages to 9. The truth is simulated here from the textbook matrices, not
// from the filter's code.
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "filter_test_support.hpp"
#include "moccd/kinematic_filter.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;

namespace {

constexpr Real kDt = 0.04;
constexpr int kRuns = 100;
// Fewer frames a run in the slow builds (test_length.hpp): the bands depend on kRuns only.
constexpr int kSteps = test::test_count(100, 20);

// One parameter's transition and process noise per unit spectral density (Bar-Shalom et al.,
// Eq. 6.2.2-12 for CV, 6.2.3-8 for CA; CP is the random walk).
void textbook_model(int order, Real dt, Eigen::Matrix3d* f, Eigen::Matrix3d* q) {
  f->setZero();
  q->setZero();
  const Real d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
  if (order == 0) {
    (*f)(0, 0) = 1;
    (*q)(0, 0) = dt;
  } else if (order == 1) {
    f->topLeftCorner<2, 2>() << 1, dt, 0, 1;
    q->topLeftCorner<2, 2>() << d3 / 3, d2 / 2, d2 / 2, dt;
  } else {
    *f << 1, dt, d2 / 2, 0, 1, dt, 0, 0, 1;
    *q << d5 / 20, d4 / 8, d3 / 6, d4 / 8, d3 / 3, d2 / 2, d3 / 6, d2 / 2, dt;
  }
}

// Two-sided 99 % bounds of the mean of `runs` chi-square variables with `dof` degrees of freedom
// each (their sum is chi-square with runs * dof), by the Wilson-Hilferty approximation, which is
// accurate to a fraction of a percent at these hundreds of degrees of freedom.
void chi_square_mean_bounds(int dof, int runs, Real* lo, Real* hi) {
  const Real nu = static_cast<Real>(dof) * runs;
  const Real z = 2.5758;  // 99.5 % quantile of the standard normal
  const Real s = std::sqrt(2 / (9 * nu));
  *lo = nu * std::pow(1 - 2 / (9 * nu) - z * s, 3) / runs;
  *hi = nu * std::pow(1 - 2 / (9 * nu) + z * s, 3) / runs;
}

struct Consistency {
  Real mean_nees;
  Real mean_nis;
};

// kRuns Monte Carlo runs of kSteps frames. With `moccd_cov` the filter is given the covariance S
// of a fit and the truth is measured with the covariance the filter documents that it uses,
// S + diag(floor^2) (S is below the ceiling); without it, with measurement_sigma. The truth's
// measurement noise is `truth_noise_scale` times what the filter assumes (1: consistent).
Consistency simulate(MotionModel model, const PhiCov* moccd_cov, Real truth_noise_scale,
                     std::uint64_t seed) {
  const KinematicNoise noise;
  const int order = motion_model_order(model);
  const int n = motion_model_state_dim(model);
  const Phi psd = per_parameter(order == 0   ? noise.cp_velocity_psd
                                : order == 1 ? noise.cv_acceleration_psd
                                             : noise.ca_jerk_psd);
  Eigen::Matrix3d f1, q1;
  textbook_model(order, kDt, &f1, &q1);
  const int block = order + 1;

  PhiCov r = test::diagonal_cov(noise.measurement_sigma);
  if (moccd_cov != nullptr) {
    r = *moccd_cov;
    r.diagonal() += per_parameter(noise.moccd_floor_sigma).array().square().matrix();
  }
  const PhiCov r_factor = truth_noise_scale * PhiCov(r.llt().matrixL());
  const PhiCov initial_cov = test::diagonal_cov(noise.measurement_sigma);
  const Phi initial_sigma[3] = {per_parameter(noise.measurement_sigma),
                                per_parameter(noise.initial_velocity_sigma),
                                per_parameter(noise.initial_acceleration_sigma)};

  test::Gaussian gauss(seed);
  Real nees_sum = 0, nis_sum = 0;
  for (int run_index = 0; run_index < kRuns; ++run_index) {
    // truth(d, i): derivative d of parameter i, drawn from the filter's initial distribution.
    Eigen::Matrix<Real, 3, kPhiDim> truth = Eigen::Matrix<Real, 3, kPhiDim>::Zero();
    for (int d = 0; d < block; ++d) {
      for (int i = 0; i < kPhiDim; ++i) truth(d, i) = initial_sigma[d](i) * gauss();
    }
    truth.row(0) += test::typical_phi().transpose();
    KinematicFilter filter;
    CHECK(ok(filter.init(model, noise, test::typical_phi(), initial_cov)));
    for (int step = 0; step < kSteps; ++step) {
      for (int i = 0; i < kPhiDim; ++i) {
        const Eigen::MatrixXd q = q1.topLeftCorner(block, block) * psd(i);
        const Eigen::MatrixXd l = q.llt().matrixL();
        Eigen::VectorXd w(block);
        for (int d = 0; d < block; ++d) w(d) = gauss();
        const Eigen::VectorXd s = f1.topLeftCorner(block, block) * truth.col(i).head(block) + l * w;
        truth.col(i).head(block) = s;
      }
      Phi v;
      for (int i = 0; i < kPhiDim; ++i) v(i) = gauss();
      const Phi z = truth.row(0).transpose() + r_factor * v;
      CHECK(ok(filter.predict(kDt)));
      CHECK(ok(moccd_cov != nullptr ? filter.update(z, *moccd_cov) : filter.update(z)));
      nis_sum += filter.last_nis();

      Eigen::VectorXd e(n);
      for (int d = 0; d < block; ++d) {
        for (int i = 0; i < kPhiDim; ++i) e(d * kPhiDim + i) = truth(d, i) - filter.state()(d * kPhiDim + i);
      }
      for (int i : {kAlpha1, kBeta1, kAlpha2, kBeta2}) e(i) = wrap_angle(e(i));
      const Eigen::MatrixXd p = filter.state_cov().topLeftCorner(n, n);
      nees_sum += e.dot(p.llt().solve(e));
    }
  }
  return Consistency{nees_sum / (kRuns * kSteps), nis_sum / (kRuns * kSteps)};
}

// A fit's covariance with correlations between the elbow position and the forearm angles, as the
// geometry couples them.
PhiCov correlated_fit_cov() {
  PhiCov s = test::diagonal_cov(PhiGroups{0.01, 0.03, 0.004});
  s(kP1x, kBeta1) = s(kBeta1, kP1x) = 0.5 * 0.01 * 0.03;
  s(kP1z, kAlpha1) = s(kAlpha1, kP1z) = -0.4 * 0.01 * 0.03;
  s(kR1, kR4) = s(kR4, kR1) = 0.3 * 0.004 * 0.004;
  return s;
}

// The bounds are those of the mean at a single frame over kRuns runs; the mean over kSteps
// correlated frames varies less, so they are conservative. A process or measurement noise that
// the filter got wrong by a factor of two moves the mean by far more than the band.
void check_consistent(MotionModel model, const Consistency& c) {
  Real lo = 0, hi = 0;
  const int n = motion_model_state_dim(model);
  chi_square_mean_bounds(n, kRuns, &lo, &hi);
  if (std::getenv("MOCCD_VERBOSE") != nullptr) std::printf("%s NEES %.3f [%.2f, %.2f] NIS %.3f\n", motion_model_name(model), c.mean_nees, lo, hi, c.mean_nis);
  CHECK_TEXT(c.mean_nees > lo && c.mean_nees < hi, motion_model_name(model));
  chi_square_mean_bounds(kPhiDim, kRuns, &lo, &hi);
  CHECK_TEXT(c.mean_nis > lo && c.mean_nis < hi, motion_model_name(model));
}

}  // namespace

TEST_GROUP(KinematicConsistency){};

TEST(KinematicConsistency, NeesAndNisMatchTheirDimensionsWithFixedMeasurementNoise) {
  for (int m = 0; m < 3; ++m) {
    const MotionModel model = test::model_at(m);
    check_consistent(model, simulate(model, nullptr, 1.0, 2024 + m));
  }
}

TEST(KinematicConsistency, NeesAndNisMatchTheirDimensionsWithTheMoccdCovariance) {
  const PhiCov s = correlated_fit_cov();
  for (int m = 0; m < 3; ++m) {
    const MotionModel model = test::model_at(m);
    check_consistent(model, simulate(model, &s, 1.0, 4048 + m));
  }
}

// The test can fail: a filter whose measurements are noisier than it is told (twice the sigma)
// is flagged by both figures, for each model.
TEST(KinematicConsistency, AnInconsistentFilterIsDetected) {
  const PhiCov s = correlated_fit_cov();
  for (int m = 0; m < 3; ++m) {
    const MotionModel model = test::model_at(m);
    const Consistency c = simulate(model, &s, 2.0, 99 + m);
    Real lo = 0, hi = 0;
    chi_square_mean_bounds(motion_model_state_dim(model), kRuns, &lo, &hi);
    CHECK_TEXT(c.mean_nees > hi, motion_model_name(model));
    chi_square_mean_bounds(kPhiDim, kRuns, &lo, &hi);
    CHECK_TEXT(c.mean_nis > hi, motion_model_name(model));
  }
}
