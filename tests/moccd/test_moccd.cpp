// The MOCCD on views of the model's own silhouette, where the truth is exact: convergence from
// perturbed starts, the gradient against finite differences, failure paths, no heap.
#include <Eigen/Eigenvalues>
#include <cfenv>
#include <cmath>
#include <random>

#include "heap_counter.hpp"
#include "moccd/moccd.hpp"
#include "synthetic_views.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

namespace {

Phi perturbed(const Phi& truth, std::mt19937& rng, double metres, double radians) {
  std::uniform_real_distribution<double> u(-1, 1);
  Phi p = truth;
  for (int i = kP1x; i <= kP1z; ++i) p[i] += metres * u(rng);
  for (int i = kAlpha1; i <= kBeta2; ++i) p[i] += radians * u(rng);
  return p;
}

struct Scene {
  Rig rig = make_test_rig(3);
  PersonDimensions person = test_person();
  Phi truth = test_phi();
  SyntheticViews views;
  Moccd moccd;
  Scene(const ViewStyle& style = ViewStyle{}) {
    render_silhouettes(rig, person, truth, style, views);
    Message error;
    CHECK_TRUE(ok(moccd.configure(MoccdParams{}, person, error)));
  }
};

}  // namespace

TEST_GROUP(MoccdFit) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

TEST(MoccdFit, ReturnsToTheTruthFromPerturbedStartsOnCleanViews) {
  Scene scene;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Phi start = perturbed(scene.truth, rng, 0.03, 0.08);
    const MoccdResult& r = scene.moccd.fit(scene.rig, scene.views.views, start, test_prior_cov());
    CHECK_TRUE(r.usable());
    const PointErrors e = point_errors(r.mean, scene.truth, scene.person);
    const PointErrors e0 = point_errors(start, scene.truth, scene.person);
    // Clean views: within millimetres of the truth (the fingertip of a cone model is sharpest).
    if (e.max() > 0.006) {
      FAIL(StringFromFormat("trial %d: start %.3f %.3f %.3f m, result %.4f %.4f %.4f m, iters %d",
                            trial, e0.p1, e0.p2, e0.p3, e.p1, e.p2, e.p3, r.iterations)
               .asCharString());
    }
    CHECK_TRUE(r.confirmation > 0.8);
  }
}

TEST(MoccdFit, CovarianceContractsAndStaysSymmetricPositive) {
  Scene scene;
  const MoccdResult& r = scene.moccd.fit(scene.rig, scene.views.views, scene.truth, test_prior_cov());
  CHECK_TRUE(r.usable());
  DOUBLES_EQUAL(0, (r.cov - r.cov.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  Eigen::SelfAdjointEigenSolver<PhiCov> eig(r.cov);
  CHECK_TRUE(eig.eigenvalues().minCoeff() > 0);
  CHECK_TRUE(r.cov.trace() < 0.5 * test_prior_cov().trace());
}

TEST(MoccdFit, LeavesMissingCamerasOutAndSaysSo) {
  Scene scene;
  ImageView views[3] = {scene.views.views[0], ImageView{}, scene.views.views[2]};
  const MoccdResult& r = scene.moccd.fit(scene.rig, views, scene.truth, test_prior_cov());
  CHECK_TRUE(r.usable());
  LONGS_EQUAL(2, r.cameras_used);
  LONGS_EQUAL(0b101, r.camera_mask);
}

TEST(MoccdFit, NoCameraIsAFailureNotANumber) {
  Scene scene;
  ImageView none[3] = {};
  const MoccdResult& r = scene.moccd.fit(scene.rig, none, scene.truth, test_prior_cov());
  CHECK_FALSE(r.usable());
  CHECK_TRUE(r.failure == FitFailure::kNoCameras);
  CHECK_TRUE(r.mean.allFinite());
}

TEST(MoccdFit, FlatImagesGiveNoImageInformation) {
  ViewStyle flat;
  flat.limb = flat.background;
  Scene scene(flat);
  const MoccdResult& r = scene.moccd.fit(scene.rig, scene.views.views, scene.truth, test_prior_cov());
  CHECK_FALSE(r.usable());
  CHECK_TRUE(r.failure == FitFailure::kNoImageInformation);
  CHECK_TRUE(r.mean.allFinite() && r.cov.allFinite());
}

TEST(MoccdFit, SaturatedImagesAreReported) {
  ViewStyle white;
  white.background = 255;
  white.limb = 255;
  white.noise_sigma = 0;
  Scene scene(white);
  const MoccdResult& r = scene.moccd.fit(scene.rig, scene.views.views, scene.truth, test_prior_cov());
  CHECK_TRUE(r.failure == FitFailure::kSaturated);
}

TEST(MoccdFit, ContourLeavingTheImagesIsReported) {
  Scene scene;
  Phi away = scene.truth;
  away[kP1x] += 3.0;  // three metres to the side: outside every view
  const MoccdResult& r = scene.moccd.fit(scene.rig, scene.views.views, away, test_prior_cov());
  CHECK_FALSE(r.usable());
  CHECK_TRUE(r.failure == FitFailure::kContourOutside);
  CHECK_TRUE(r.mean.allFinite());
}

TEST(MoccdFit, BadPriorIsReported) {
  Scene scene;
  PhiCov singular = test_prior_cov();
  singular(3, 3) = 0;
  const MoccdResult& r = scene.moccd.fit(scene.rig, scene.views.views, scene.truth, singular);
  CHECK_TRUE(r.failure == FitFailure::kBadPrior);
  Phi nan = scene.truth;
  nan[0] = std::nan("");
  CHECK_TRUE(scene.moccd.fit(scene.rig, scene.views.views, nan, test_prior_cov()).failure ==
             FitFailure::kNonFinite);
  std::feclearexcept(FE_INVALID);
}

TEST(MoccdFit, ZeroHeapPerFit) {
  Scene scene;
  std::mt19937 rng(3);
  Phi starts[8];
  for (Phi& s : starts) s = perturbed(scene.truth, rng, 0.02, 0.05);
  HeapCounter heap;
  for (int i = 0; i < 40; ++i) scene.moccd.fit(scene.rig, scene.views.views, starts[i % 8], test_prior_cov());
  LONGS_EQUAL(0, heap.allocations());
}

TEST_GROUP(MoccdGradient) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

// The Gauss-Newton gradient is the exact gradient of half the data cost with pixels, statistics
// and pixel variances frozen: compare it with central differences of that cost.
TEST(MoccdGradient, MatchesCentralDifferencesOfTheFrozenCost) {
  Scene scene;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Phi at = perturbed(scene.truth, rng, 0.01, 0.03);
    Moccd::Linearisation lin;
    CHECK_TRUE(scene.moccd.linearise(scene.rig, scene.views.views, at, test_prior_cov(), lin) ==
               FitFailure::kNone);
    const Phi steps = (Phi() << 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-7, 1e-7).finished();
    for (int i = 0; i < kPhiDim; ++i) {
      Phi plus = at, minus = at;
      plus[i] += steps[i];
      minus[i] -= steps[i];
      const double fd = 0.5 * (scene.moccd.frozen_data_cost(scene.rig, plus) -
                               scene.moccd.frozen_data_cost(scene.rig, minus)) /
                        (2 * steps[i]);
      const double scale = std::max(1.0, lin.gradient.cwiseAbs().maxCoeff());
      // The Gaussian table's density and the slope of its linearly interpolated CDF differ by up
      // to a few 1e-4 of the largest derivative (1/256 steps); anything beyond 1e-3 is a bug.
      if (std::abs(fd - lin.gradient[i]) > 1e-3 * scale) {
        FAIL(StringFromFormat("trial %d, parameter %d: analytic %.8g, finite difference %.8g",
                              trial, i, lin.gradient[i], fd)
                 .asCharString());
      }
    }
  }
}
