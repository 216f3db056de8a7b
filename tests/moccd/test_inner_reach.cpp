// The MOCCD's inner reach (MoccdParams::inner_reach_of_width, docs/moccd.md step 3): on a limb
// narrower than the window, the pixels inside the silhouette reach at most 0.8 of its projected
// width, so that the statistics of the inner side are not mixed with the background beyond the
// far edge. A scene where that background is of another grey than the near one shows it.
#include <algorithm>
#include <cfenv>
#include <cstdio>
#include <random>

#include "moccd/contour.hpp"
#include "moccd/moccd.hpp"
#include "synthetic_views.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

namespace {

constexpr double kLimbGrey = 170;
constexpr double kNearGrey = 80;
constexpr double kFarGrey = 20;

// Which side of the projected limb axis (p1, p2, p3) a pixel lies on: the sign of the cross
// product with the nearest of the two segments.
bool beyond_axis(const Vec2 axis[3], const Vec2& pixel) {
  double nearest = 1e18;
  bool beyond = false;
  for (int s = 0; s < 2; ++s) {
    const Vec2 d = axis[s + 1] - axis[s];
    const double t = std::clamp((pixel - axis[s]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double distance = (axis[s] + t * d - pixel).norm();
    if (distance < nearest) {
      nearest = distance;
      beyond = d.x() * (pixel.y() - axis[s].y()) - d.y() * (pixel.x() - axis[s].x()) > 0;
    }
  }
  return beyond;
}

// The silhouette of `phi` over a background of near_grey on one side of the limb's axis and of
// far_grey on the other. Both renderings use the same noise seed, so the limb's pixels are the
// same in either, and each edge is antialiased against the background beside it.
void render_two_backgrounds(const Rig& rig, const PersonDimensions& person, const Phi& phi,
                            double near_grey, double far_grey, SyntheticViews& out) {
  ViewStyle style;
  style.limb = kLimbGrey;
  style.background = near_grey;
  render_silhouettes(rig, person, phi, style, out);
  SyntheticViews far;
  style.background = far_grey;
  render_silhouettes(rig, person, phi, style, far);
  const LimbPoints points = limb_points(phi, person);
  for (int c = 0; c < rig.camera_count; ++c) {
    Vec2 axis[3];
    CHECK_TRUE(rig.cameras[c].project(points.p1, &axis[0]) == Projection::kOk);
    CHECK_TRUE(rig.cameras[c].project(points.p2, &axis[1]) == Projection::kOk);
    CHECK_TRUE(rig.cameras[c].project(points.p3, &axis[2]) == Projection::kOk);
    const CameraIntrinsics& in = rig.cameras[c].intrinsics();
    for (int y = 0; y < in.height; ++y) {
      for (int x = 0; x < in.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(in.width) +
                              static_cast<std::size_t>(x);
        if (beyond_axis(axis, Vec2(x, y))) out.pixels[c][i] = far.pixels[c][i];
      }
    }
  }
}

struct Outcome {
  double worst_m = 0;  // largest point error over the fits
  int off = 0;         // fits that ended more than 3 cm off
};

// Fits from the truth and from starts 2 cm and 0.05 rad off (fixed seed), with the given reach.
Outcome fit_from_starts(const Rig& rig, const PersonDimensions& person, const Phi& truth,
                        const SyntheticViews& views, Real inner_reach_of_width, int starts) {
  MoccdParams params;
  params.inner_reach_of_width = inner_reach_of_width;
  Moccd moccd;
  Message error;
  CHECK_TRUE(ok(moccd.configure(params, person, error)));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Outcome outcome;
  for (int t = 0; t < starts; ++t) {
    Phi start = truth;
    if (t > 0) {
      for (int i = kP1x; i <= kP1z; ++i) start[i] += 0.02 * u(rng);
      for (int i = kAlpha1; i <= kBeta2; ++i) start[i] += 0.05 * u(rng);
    }
    const MoccdResult& r = moccd.fit(rig, views.views, start, test_prior_cov());
    CHECK_TRUE(r.usable());
    const double error_m = point_errors(r.mean, truth, person).max();
    outcome.worst_m = std::max(outcome.worst_m, error_m);
    if (error_m > 0.03) ++outcome.off;
  }
  return outcome;
}

}  // namespace

TEST_GROUP(MoccdInnerReach) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

// The test limb 1.75 m away: at most 26 px wide, less than the 40 px the window reaches at the
// start of a fit. Measured (host, these seeds), worst point error over the truth and nine starts:
// with the inner reach 0.45 cm; with inner_reach_of_width = 0, 6.8 cm, two of the nine starts
// ending 5.9 and 6.8 cm off, the others within 0.45 cm. Over one background grey on both sides the
// full window does no harm (worst 0.22 cm): it is the far background that pulls the fit off. Not
// every far grey does: one brighter than the limb (near 80 and far 230, near 230 and far 255) lost no
// start with either setting; this scene is one where it matters.
TEST(MoccdInnerReach, KeepsTheFarBackgroundOfANarrowLimbOutOfTheInnerSide) {
  const Rig rig = make_test_rig(3);
  const PersonDimensions person = test_person();
  Phi truth = test_phi();
  truth[kP1z] = 1.75;

  LimbContour contour;
  Message error;
  CHECK_TRUE(ok(contour.configure(person, MoccdParams{}.samples_per_camera, error)));
  static CameraContour projected;
  CHECK_TRUE(ok(contour.compute(truth, rig.cameras[0], projected)));
  double widest_px = 0;
  for (int k = 0; k < projected.sample_count; ++k) widest_px = std::max(widest_px, projected.samples[k].width_px);
  CHECK_TRUE(widest_px < MoccdParams{}.max_half_window);  // the premise: a window crosses the limb

  // Trials 2 and 5 are the starts that the full window loses; the slow builds keep them.
  const int starts = test_count(10, 6);
  SyntheticViews two_greys;
  render_two_backgrounds(rig, person, truth, kNearGrey, kFarGrey, two_greys);
  const Outcome reach = fit_from_starts(rig, person, truth, two_greys, MoccdParams{}.inner_reach_of_width, starts);
  const Outcome full = fit_from_starts(rig, person, truth, two_greys, 0, starts);
  SyntheticViews one_grey;
  render_two_backgrounds(rig, person, truth, kNearGrey, kNearGrey, one_grey);
  const Outcome full_one_grey = fit_from_starts(rig, person, truth, one_grey, 0, starts);
  std::printf("limb at most %.1f px wide; inner reach: worst %.4f m; full window: worst %.4f m, %d of %d"
              " off; one grey: worst %.4f m\n",
              widest_px, reach.worst_m, full.worst_m, full.off, starts, full_one_grey.worst_m);

  CHECK_TRUE(reach.worst_m < 0.01);
  CHECK_TRUE(full.off >= 2);
  CHECK_TRUE(full_one_grey.worst_m < 0.01);
}
