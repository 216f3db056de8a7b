// The MOCCD on views of the model's own silhouette, where the truth is exact: convergence from
// perturbed starts, the gradient against finite differences, failure paths, no heap.
#include <Eigen/Eigenvalues>
#include <cfenv>
#include <cmath>
#include <random>

#include "heap_counter.hpp"
#include "moccd/contour.hpp"
#include "moccd/moccd.hpp"
#include "synthetic_views.hpp"
#include "test_length.hpp"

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

// RMS over cameras and sample points of how far the contour of `a` lies from that of `b` along
// b's normals, in pixels: what the images can see of the difference between two poses.
static double contour_offset_px(const Scene& scene, const Phi& a, const Phi& b) {
  LimbContour limb;
  Message error;
  CHECK_TRUE(ok(limb.configure(scene.person, 48, error)));
  double sum = 0;
  int n = 0;
  for (int c = 0; c < scene.rig.camera_count; ++c) {
    CameraContour ca, cb;
    CHECK_TRUE(ok(limb.compute(a, scene.rig.cameras[c], ca)));
    CHECK_TRUE(ok(limb.compute(b, scene.rig.cameras[c], cb)));
    for (int k = 0; k < cb.sample_count; ++k) {
      const double d = cb.samples[k].normal.dot(ca.samples[k].point - cb.samples[k].point);
      sum += d * d;
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

// The confirmation measurement separates converged fits from failed ones. Failed: a prior so tight
// (0.5 mm, 1 mrad) around a pose 1 to 3 cm and 0.025 to 0.075 rad off that the fit cannot leave
// it, as a fit stuck in a local minimum is. Every converged fit must score above the tracker's
// tracking threshold (0.6); every stuck fit whose contour lies more than 4 px off the silhouette
// (RMS) below its degraded threshold (0.4), and one within 1.5 px (the confirmation's tolerance)
// above 0.6. In between the measure falls gradually (measured: 2.2 to 3.4 px give 0.59 to 0.45).
// An offset mostly in depth moves the contours little: no image measure can see it.
TEST(MoccdFit, ConfirmationSeparatesConvergedFromStuckFits) {
  Scene scene;
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss(0, 1);
  Phi tight_sigma;
  tight_sigma << 5e-4, 5e-4, 5e-4, 1e-3, 1e-3, 1e-3, 1e-3, 5e-4, 5e-4;
  const PhiCov tight = tight_sigma.cwiseProduct(tight_sigma).asDiagonal();
  int failed_fits = 0;
  const int trials = test_count(24, 8);
  for (int trial = 0; trial < trials; ++trial) {
    const MoccdResult& good =
        scene.moccd.fit(scene.rig, scene.views.views, perturbed(scene.truth, rng, 0.02, 0.05),
                        test_prior_cov());
    CHECK_TRUE(good.usable());
    const double converged = good.confirmation;
    // Exactly `size` from the truth at p1, and size * 2.5 rad on every angle.
    const double size = 0.01 + 0.02 * (trial % 8) / 7.0;
    Phi off = scene.truth;
    off.head<3>() += size * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    for (int i = kAlpha1; i <= kBeta2; ++i) off[i] += (rng() & 1 ? 2.5 : -2.5) * size;
    const MoccdResult& stuck = scene.moccd.fit(scene.rig, scene.views.views, off, tight);
    const double offset_px = contour_offset_px(scene, stuck.mean, scene.truth);
    if (offset_px > 4) ++failed_fits;
    if (!(converged > 0.6) || (offset_px > 4 && !(stuck.confirmation < 0.4)) ||
        (offset_px < 1.5 && !(stuck.confirmation > 0.6))) {
      FAIL(StringFromFormat("trial %d: converged %.3f, stuck %.3f with its contour %.1f px off",
                            trial, converged, stuck.confirmation, offset_px)
               .asCharString());
    }
  }
  CHECK_TRUE(failed_fits >= trials / 4);  // the test must see failed fits to say anything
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

// The truth bends its wrist by about 0.18 rad; with the range set below that the fit ends at the
// edge of the range, started inside it or beyond it, and the default range leaves the truth be.
TEST(MoccdFit, KeepsTheWristWithinItsAnatomicalRange) {
  Scene scene;
  const Real bend = wrist_bend(scene.truth);
  CHECK_TRUE(bend > 0.15);
  const MoccdResult& free_fit = scene.moccd.fit(scene.rig, scene.views.views, scene.truth, test_prior_cov());
  CHECK_TRUE(free_fit.usable());
  DOUBLES_EQUAL(bend, wrist_bend(free_fit.mean), 0.02);

  MoccdParams narrow;
  narrow.max_wrist_bend = 0.5 * bend;
  Message error;
  CHECK_TRUE(ok(scene.moccd.configure(narrow, scene.person, error)));
  Phi folded = scene.truth;
  folded[kAlpha2] += 2.5;  // far beyond any wrist
  for (const Phi& start : {scene.truth, folded}) {
    const MoccdResult& r = scene.moccd.fit(scene.rig, scene.views.views, start, test_prior_cov());
    CHECK_TRUE(r.mean.allFinite());
    CHECK_TRUE(wrist_bend(r.mean) <= narrow.max_wrist_bend + 1e-9);
  }
}

// sigma on a 2 % log grid: the window widths change by at most 1 %, so on clean views the fit
// lands where the exact one does, to well under a millimetre; a step beyond 0.5 is refused.
TEST(MoccdFit, QuantisedSigmaFitsLikeTheExactOne) {
  Scene scene;
  std::mt19937 rng(11);
  const Phi start = perturbed(scene.truth, rng, 0.02, 0.05);
  const MoccdResult& exact_result = scene.moccd.fit(scene.rig, scene.views.views, start, test_prior_cov());
  CHECK_TRUE(exact_result.usable());
  const Phi exact = exact_result.mean;
  MoccdParams quantised;
  quantised.sigma_quantum = 0.02;
  Message error;
  CHECK_TRUE(ok(scene.moccd.configure(quantised, scene.person, error)));
  const MoccdResult& r = scene.moccd.fit(scene.rig, scene.views.views, start, test_prior_cov());
  CHECK_TRUE(r.usable());
  // The rounding must have changed the arithmetic (else this test would pass for a no-op), by
  // less than a millimetre at the model's points.
  CHECK_FALSE(r.mean == exact);
  CHECK_TRUE(point_errors(r.mean, exact, scene.person).max() < 0.001);
  CHECK_TRUE(point_errors(r.mean, scene.truth, scene.person).max() < 0.006);
  // Back to 0, the fit is the exact one again, bit for bit.
  quantised.sigma_quantum = 0;
  CHECK_TRUE(ok(scene.moccd.configure(quantised, scene.person, error)));
  CHECK_TRUE(scene.moccd.fit(scene.rig, scene.views.views, start, test_prior_cov()).mean == exact);
  quantised.sigma_quantum = 0.6;
  CHECK_TRUE(scene.moccd.configure(quantised, scene.person, error) == Status::kInvalidArgument);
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

// The covariance the fit reports against the spread of its results over noise seeds: the same
// scene with 40 different sensor-noise draws, each fitted from the truth, compared along each
// principal direction of the reported covariance as the ratio of the empirical variance to the
// reported one. With 39 degrees of freedom that ratio scatters by about +-45 % (95 %) around its
// true value. A safety system must not get a covariance that is too small: no direction may be
// overconfident by more than a factor 2 in variance. The slow builds use 16 seeds, whose ratios
// scatter by about a factor 2 (15 degrees of freedom: 0.4 to 1.8 at 95 %), so they allow 3. Measured: ratios 0.09 to 1.25, i.e. the
// report is up to about 3 times too wide in standard deviation along a few directions, never
// too narrow.
TEST(MoccdFit, CovarianceMatchesTheSpreadOverNoiseSeeds) {
  constexpr int kSeeds = test_count(40, 16);
  const double max_ratio = kShortTests ? 3.0 : 2.0;
  Phi results[kSeeds];
  PhiCov reported = PhiCov::Zero();
  const Rig rig = make_test_rig(3);
  const PersonDimensions person = test_person();
  const Phi truth = test_phi();
  Moccd moccd;
  Message error;
  CHECK_TRUE(ok(moccd.configure(MoccdParams{}, person, error)));
  for (int s = 0; s < kSeeds; ++s) {
    ViewStyle style;
    style.noise_sigma = 8;
    style.seed = 100 + s;
    SyntheticViews views;
    render_silhouettes(rig, person, truth, style, views);
    const MoccdResult& r = moccd.fit(rig, views.views, truth, test_prior_cov());
    CHECK_TRUE(r.usable());
    results[s] = r.mean;
    reported += r.cov / kSeeds;
  }
  Phi mean = Phi::Zero();
  for (const Phi& r : results) mean += r / kSeeds;
  PhiCov spread = PhiCov::Zero();
  for (const Phi& r : results) spread += (r - mean) * (r - mean).transpose() / (kSeeds - 1);
  // Principal directions of the reported covariance; the ratio of spread to report along each.
  Eigen::SelfAdjointEigenSolver<PhiCov> eig(reported);
  for (int i = 0; i < kPhiDim; ++i) {
    const Phi v = eig.eigenvectors().col(i);
    const double ratio = v.dot(spread * v) / eig.eigenvalues()(i);
    if (!(ratio < max_ratio && ratio > 1.0 / 16)) {
      FAIL(StringFromFormat("direction %d: reported sd %.3g, spread sd %.3g, variance ratio %.2f", i,
                            std::sqrt(eig.eigenvalues()(i)), std::sqrt(v.dot(spread * v)), ratio)
               .asCharString());
    }
  }
}
