// The filters' numerics: angle wrapping, covariances over long runs, the conditioning of the
// MOCCD's covariance, and every failure path leaving the filter as it was.
#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "filter_test_support.hpp"
#include "moccd/kinematic_filter.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;

namespace {

constexpr Real kDt = 0.04;
constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();
constexpr Real kInf = std::numeric_limits<Real>::infinity();

KinematicFilter started(MotionModel model, const Phi& phi) {
  KinematicFilter filter;
  const KinematicNoise noise;
  CHECK(ok(filter.init(model, noise, phi, test::diagonal_cov(noise.measurement_sigma))));
  return filter;
}

// A random covariance as a MOCCD might return: correlated, with variances spread over
// 10^-8 .. 10^2 so that both the floor and the ceiling act.
PhiCov random_moccd_cov(test::Gaussian& gauss) {
  PhiCov a;
  for (int c = 0; c < kPhiDim; ++c) {
    for (int r = 0; r < kPhiDim; ++r) a(r, c) = gauss();
  }
  const Real scale = std::pow(10.0, -8 + 10 * gauss.uniform_open());
  return scale * (a * a.transpose() / kPhiDim + 0.01 * PhiCov::Identity());
}

// Everything a failed call must leave untouched.
struct Snapshot {
  explicit Snapshot(const KinematicFilter& f)
      : x(f.state()), p(f.state_cov()), predicted(f.predicted_phi()), predicted_cov(f.predicted_cov()),
        posterior(f.phi()), posterior_cov(f.cov()), nis(f.last_nis()) {}
  bool operator==(const Snapshot& o) const {
    return x == o.x && p == o.p && predicted == o.predicted && predicted_cov == o.predicted_cov &&
           posterior == o.posterior && posterior_cov == o.posterior_cov && nis == o.nis;
  }
  KinematicState x;
  KinematicCov p;
  Phi predicted;
  PhiCov predicted_cov;
  Phi posterior;
  PhiCov posterior_cov;
  Real nis;
};

}  // namespace

TEST_GROUP(AngleWrap){};

TEST(AngleWrap, WrapsIntoTheHalfOpenInterval) {
  DOUBLES_EQUAL(kPi, wrap_angle(kPi), 0);
  DOUBLES_EQUAL(kPi, wrap_angle(-kPi), 0);
  DOUBLES_EQUAL(0.5, wrap_angle(0.5 + 6 * kPi), 1e-14);
  DOUBLES_EQUAL(-0.5, wrap_angle(-0.5 - 4 * kPi), 1e-14);
  DOUBLES_EQUAL(-kPi + 0.01, wrap_angle(kPi + 0.01), 1e-14);
}

// A measurement of pi - 0.01 against a state of -pi + 0.01 is an innovation of -0.02, for each of
// the four angles, in every model; the updated angle stays wrapped and sits between the two.
TEST(AngleWrap, InnovationAcrossPiIsSmall) {
  const int angles[] = {kAlpha1, kBeta1, kAlpha2, kBeta2};
  for (int m = 0; m < 3; ++m) {
    for (int index : angles) {
      Phi state = test::typical_phi();
      state(index) = -kPi + 0.01;
      KinematicFilter filter = started(test::model_at(m), state);
      Real distance = 0;
      Phi measured = state;
      measured(index) = kPi - 0.01;
      CHECK(ok(filter.prediction_distance(measured, &distance)));
      const KinematicNoise noise;
      DOUBLES_EQUAL(0.02 / noise.measurement_sigma.angle, distance, 1e-9);
      CHECK(ok(filter.update(measured)));
      // Equal variances of state and measurement: the estimate is the midpoint, at +/-pi.
      const Real estimate = filter.phi()(index);
      CHECK(estimate <= kPi && estimate > -kPi);
      DOUBLES_EQUAL(0.0, wrap_angle(estimate - kPi), 1e-9);
      // A second measurement pulls it over to the positive side without a jump of 2 pi.
      CHECK(ok(filter.update(measured)));
      CHECK(filter.phi()(index) > kPi - 0.01 && filter.phi()(index) <= kPi);
    }
  }
}

// A spin of 3 rad/s sends beta2 around many times; the state's angle stays within (-pi, pi].
TEST(AngleWrap, StateAnglesStayWrappedWhileSpinning) {
  KinematicFilter filter = started(MotionModel::kConstantVelocity, test::typical_phi());
  Real truth = 0;
  for (int k = 0; k < 500; ++k) {
    truth = wrap_angle(truth + 3.0 * kDt);
    CHECK(ok(filter.predict(kDt)));
    const Real predicted = filter.predicted_phi()(kBeta2);
    CHECK(predicted <= kPi && predicted > -kPi);
    Phi z = test::typical_phi();
    z(kBeta2) = truth;
    CHECK(ok(filter.update(z)));
    CHECK(filter.phi()(kBeta2) <= kPi && filter.phi()(kBeta2) > -kPi);
  }
  DOUBLES_EQUAL(3.0, filter.velocity()(kBeta2), 1e-9);
}

TEST_GROUP(KinematicCovariance){};

// 10,000 frames (2,000 in the slow builds, test_length.hpp) of noisy measurements with random,
// correlated MOCCD covariances: every call succeeds, the covariances stay exactly symmetric and
// positive definite, and the posterior variances of phi never exceed the ceiling of the
// measurement covariance (the posterior is at least as certain as the measurement:
// P+ = (P^-1 + R^-1)^-1 <= R).
TEST(KinematicCovariance, SymmetricAndPositiveDefiniteOverThousandsOfSteps) {
  const KinematicNoise noise;
  const Phi ceiling_var = per_parameter(noise.moccd_ceiling_sigma).array().square();
  for (int m = 0; m < 3; ++m) {
    test::Gaussian gauss(1000 + m);
    KinematicFilter filter = started(test::model_at(m), test::typical_phi());
    const int n = filter.state_dim();
    Real smallest_eigenvalue = kInf;
    for (int k = 0; k < test::test_count(10000, 2000); ++k) {
      CHECK(ok(filter.predict(kDt)));
      Phi z = test::typical_phi();
      z(kP1x) += 0.3 * std::sin(0.01 * k) + 0.01 * gauss();
      z(kBeta1) = wrap_angle(0.002 * k + 0.05 * gauss());
      const Status status = filter.update(z, random_moccd_cov(gauss));
      CHECK(ok(status));
      const KinematicCov& p = filter.state_cov();
      CHECK(p == p.transpose());
      CHECK((filter.cov().diagonal().array() <= ceiling_var.array() * (1 + 1e-12)).all());
      if (k % 100 == 99) {
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(p.topLeftCorner(n, n)));
        smallest_eigenvalue = std::min(smallest_eigenvalue, eig.eigenvalues().minCoeff());
      }
    }
    CHECK_TEXT(smallest_eigenvalue > 0, motion_model_name(test::model_at(m)));
    CHECK(filter.predicted_cov() == filter.predicted_cov().transpose());
  }
}

TEST_GROUP(KinematicMeasurementCov){};

// R = D S D + diag(floor^2): a tiny S leaves the floor; a huge S is capped at the ceiling with its
// correlations intact; an ordinary S gains the floor's variance.
TEST(KinematicMeasurementCov, FloorAddsAndCeilingCaps) {
  const KinematicNoise noise;
  const Phi floor_var = per_parameter(noise.moccd_floor_sigma).array().square();
  const Phi ceiling_var = per_parameter(noise.moccd_ceiling_sigma).array().square();
  // The effect of R on the update shows in the posterior of a CP filter with a known prior P:
  // P+ = (P^-1 + R^-1)^-1, checked for diagonal cases where it is scalar per parameter.
  const PhiCov prior = test::diagonal_cov(noise.measurement_sigma);
  const Real s_values[] = {1e-12, 1e-4, 1e4};
  for (Real s : s_values) {
    KinematicFilter filter;
    CHECK(ok(filter.init(MotionModel::kConstantPosition, noise, test::typical_phi(), prior)));
    CHECK(ok(filter.update(test::typical_phi(), PhiCov::Identity() * s)));
    for (int i = 0; i < kPhiDim; ++i) {
      const Real r = std::min(s, ceiling_var(i) - floor_var(i)) + floor_var(i);
      const Real expected = prior(i, i) * r / (prior(i, i) + r);
      DOUBLES_EQUAL(expected, filter.cov()(i, i), 1e-12 * expected);
    }
  }
}

// A measurement exactly at the prediction with a strongly correlated covariance: the ceiling
// scales rows and columns, so the posterior is the same as with the scaled S computed here.
TEST(KinematicMeasurementCov, CeilingKeepsCorrelations) {
  const KinematicNoise noise;
  const Phi floor_var = per_parameter(noise.moccd_floor_sigma).array().square();
  const Phi ceiling_var = per_parameter(noise.moccd_ceiling_sigma).array().square();
  test::Gaussian gauss(7);
  PhiCov a;
  for (int c = 0; c < kPhiDim; ++c) {
    for (int r = 0; r < kPhiDim; ++r) a(r, c) = gauss();
  }
  const PhiCov s = 100.0 * a * a.transpose() + PhiCov::Identity();  // every variance above the ceiling
  Phi d;
  for (int i = 0; i < kPhiDim; ++i) d(i) = std::sqrt((ceiling_var(i) - floor_var(i)) / s(i, i));
  PhiCov r = d.asDiagonal() * s * d.asDiagonal();
  r.diagonal() += floor_var;
  const PhiCov prior = test::diagonal_cov(noise.measurement_sigma);
  const PhiCov expected = prior - prior * (prior + r).inverse() * prior;  // reference only
  KinematicFilter filter;
  CHECK(ok(filter.init(MotionModel::kConstantPosition, noise, test::typical_phi(), prior)));
  CHECK(ok(filter.update(test::typical_phi(), s)));
  CHECK((filter.cov() - expected).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_GROUP(KinematicFailure){};

TEST(KinematicFailure, NonFiniteMeasurementLeavesTheStateIntact) {
  const Real bad_values[] = {kNaN, kInf, -kInf};
  for (int m = 0; m < 3; ++m) {
    KinematicFilter filter = started(test::model_at(m), test::typical_phi());
    CHECK(ok(filter.predict(kDt)));
    CHECK(ok(filter.update(test::typical_phi())));
    CHECK(ok(filter.predict(kDt)));
    const Snapshot before(filter);
    for (Real bad : bad_values) {
      Phi z = test::typical_phi();
      z(kAlpha2) = bad;
      LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(filter.update(z)));
      LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
                  static_cast<int>(filter.update(z, PhiCov::Identity() * 1e-4)));
      Real distance = -1;
      LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
                  static_cast<int>(filter.prediction_distance(z, &distance)));
      DOUBLES_EQUAL(-1, distance, 0);
      PhiCov cov = PhiCov::Identity() * 1e-4;
      cov(2, 5) = bad;
      cov(5, 2) = bad;
      LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
                  static_cast<int>(filter.update(test::typical_phi(), cov)));
      LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(filter.predict(bad)));
      CHECK(Snapshot(filter) == before);
    }
  }
}

TEST(KinematicFailure, NonPositiveDefiniteMeasurementCovIsRejected) {
  PhiCov negative = PhiCov::Identity() * 1e-4;
  negative(4, 4) = -1e-4;
  PhiCov singular = PhiCov::Identity() * 1e-4;
  singular(6, 6) = 0;
  PhiCov indefinite = PhiCov::Identity() * 1e-4;  // correlation 2: not a covariance
  indefinite(0, 1) = indefinite(1, 0) = 2e-4;
  PhiCov asymmetric = PhiCov::Identity() * 1e-4;
  asymmetric(0, 1) = 1e-5;
  const PhiCov zero = PhiCov::Zero();
  const PhiCov* bad[] = {&negative, &singular, &indefinite, &asymmetric, &zero};
  for (int m = 0; m < 3; ++m) {
    KinematicFilter filter = started(test::model_at(m), test::typical_phi());
    CHECK(ok(filter.predict(kDt)));
    const Snapshot before(filter);
    for (const PhiCov* cov : bad) {
      LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
                  static_cast<int>(filter.update(test::typical_phi(), *cov)));
      CHECK(Snapshot(filter) == before);
    }
    CHECK(ok(filter.update(test::typical_phi(), PhiCov::Identity() * 1e-4)));
  }
}

TEST(KinematicFailure, BadTimeStepsAreRejected) {
  const KinematicNoise noise;
  const Real bad_steps[] = {0.0, -kDt, noise.max_interval_s * 1.01, kNaN, kInf};
  for (int m = 0; m < 3; ++m) {
    KinematicFilter filter = started(test::model_at(m), test::typical_phi());
    const Snapshot before(filter);
    for (Real dt : bad_steps) {
      LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(filter.predict(dt)));
      CHECK(Snapshot(filter) == before);
    }
    CHECK(ok(filter.predict(noise.max_interval_s)));
  }
}

TEST(KinematicFailure, BadInitAndResetAreRejected) {
  const KinematicNoise good_noise;
  const PhiCov cov = test::diagonal_cov(good_noise.measurement_sigma);
  KinematicFilter fresh;
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(fresh.predict(kDt)));
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(fresh.update(test::typical_phi())));
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(fresh.reset(test::typical_phi(), cov)));
  CHECK_FALSE(fresh.initialised());

  KinematicNoise negative = good_noise;
  negative.cv_acceleration_psd.angle = -1;
  KinematicNoise nan = good_noise;
  nan.measurement_sigma.radius = kNaN;
  KinematicNoise inverted = good_noise;
  inverted.moccd_floor_sigma.position = inverted.moccd_ceiling_sigma.position;
  KinematicNoise no_interval = good_noise;
  no_interval.max_interval_s = 0;
  for (const KinematicNoise* noise : {&negative, &nan, &inverted, &no_interval}) {
    LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
                static_cast<int>(fresh.init(MotionModel::kConstantVelocity, *noise,
                                            test::typical_phi(), cov)));
  }
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(fresh.init(static_cast<MotionModel>(3), good_noise,
                                          test::typical_phi(), cov)));
  CHECK_FALSE(fresh.initialised());

  KinematicFilter filter = started(MotionModel::kConstantAcceleration, test::typical_phi());
  CHECK(ok(filter.predict(kDt)));
  const Snapshot before(filter);
  Phi nan_phi = test::typical_phi();
  nan_phi(kR1) = kNaN;
  PhiCov not_pd = cov;
  not_pd(8, 8) = -1;
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(filter.reset(nan_phi, cov)));
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(filter.reset(test::typical_phi(), not_pd)));
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(filter.init(MotionModel::kConstantPosition, good_noise, nan_phi, cov)));
  CHECK(Snapshot(filter) == before);
  CHECK(filter.model() == MotionModel::kConstantAcceleration);
}

TEST_GROUP(KinematicReset){};

// After a loss: phi and its covariance as given, derivatives zero with the initial sigmas and no
// correlation with phi; the next prediction of CV and CA is then phi itself.
TEST(KinematicReset, ZeroesTheDerivatives) {
  const KinematicNoise noise;
  for (int m = 0; m < 3; ++m) {
    KinematicFilter filter = started(test::model_at(m), test::typical_phi());
    for (int k = 1; k <= 50; ++k) {  // build up a velocity and an acceleration
      Phi z = test::typical_phi();
      z(kP1y) += 0.5 * (kDt * k) * (kDt * k);
      CHECK(ok(filter.predict(kDt)));
      CHECK(ok(filter.update(z)));
    }
    Phi coarse = test::typical_phi();
    coarse(kP1z) = 1.2;
    const PhiCov coarse_cov = PhiCov::Identity() * 0.01;
    CHECK(ok(filter.reset(coarse, coarse_cov)));
    CHECK(filter.phi() == coarse);
    CHECK(filter.cov() == coarse_cov);
    CHECK(filter.velocity() == Phi::Zero());
    CHECK(filter.acceleration() == Phi::Zero());
    const int n = filter.state_dim();
    const KinematicCov& p = filter.state_cov();
    if (n > kPhiDim) {
      CHECK(p.block(0, kPhiDim, kPhiDim, n - kPhiDim).isZero(0));
      DOUBLES_EQUAL(noise.initial_velocity_sigma.position * noise.initial_velocity_sigma.position,
                    p(kPhiDim, kPhiDim), 0);
    }
    if (n > 2 * kPhiDim) {
      DOUBLES_EQUAL(noise.initial_acceleration_sigma.angle * noise.initial_acceleration_sigma.angle,
                    p(2 * kPhiDim + kAlpha1, 2 * kPhiDim + kAlpha1), 0);
    }
    CHECK(ok(filter.predict(kDt)));
    CHECK((filter.predicted_phi() - coarse).cwiseAbs().maxCoeff() < 1e-15);
  }
}

// Frames without a measurement: predict() continues from the last prediction (coasting), so two
// predictions of dt are one of 2 dt, and the posterior accessors still show the last update.
TEST(KinematicReset, CoastingPredictsFromThePrediction) {
  for (int m = 1; m < 3; ++m) {
    KinematicFilter a = started(test::model_at(m), test::typical_phi());
    for (int k = 1; k <= 20; ++k) {
      Phi z = test::typical_phi();
      z(kP1x) += 0.8 * kDt * k;
      CHECK(ok(a.predict(kDt)));
      CHECK(ok(a.update(z)));
    }
    KinematicFilter b = a;
    const Phi posterior = a.phi();
    CHECK(ok(a.predict(kDt)));
    CHECK(ok(a.predict(kDt)));
    CHECK(ok(b.predict(2 * kDt)));
    CHECK((a.predicted_phi() - b.predicted_phi()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((a.predicted_cov() - b.predicted_cov()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(a.phi() == posterior);
    const Real t = 2 * kDt;
    DOUBLES_EQUAL(posterior(kP1x) + t * a.velocity()(kP1x) + t * t / 2 * a.acceleration()(kP1x),
                  a.predicted_phi()(kP1x), 1e-12);
  }
}
