// How far the model contour (planar cut of the paper, 13 points, Akima) lies from the exact
// perspective silhouette of the cone model it stands for, measured along each sample's normal by
// casting camera rays at the cones (algorithm-notes.md: "worth measuring"). The solid: the
// frusta between consecutive sections of limb_model::kSections, the wrist piece joining the last
// forearm section to the first hand section. Run with -v to see the figures:
//   build/host/tests/moccd_test_geometry -v -g Silhouette
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "geometry_fixtures.hpp"
#include "moccd/contour.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

namespace {

struct Frustum {
  Vec3 a;  // centre of the start section
  Vec3 u;  // unit axis
  Real length;
  Real ra, rb;  // radii at start and end
};

// Whether the ray o + lambda d (lambda > 0) meets the solid frustum.
bool ray_hits(const Frustum& f, const Vec3& o, const Vec3& d) {
  const Vec3 m = o - f.a;
  const Real h0 = m.dot(f.u), du = d.dot(f.u);
  const Vec3 mp = m - h0 * f.u, dp = d - du * f.u;
  const Real k = (f.rb - f.ra) / f.length;
  // Inside where q(lambda) = |mp + lambda dp|^2 - (ra + k h(lambda))^2 <= 0 and 0 <= h <= length.
  const Real c0 = f.ra + k * h0, c1 = k * du;
  const Real A = dp.squaredNorm() - c1 * c1, B = 2 * (mp.dot(dp) - c0 * c1), C = mp.squaredNorm() - c0 * c0;
  Real lo = 0, hi = 1e3;
  if (std::abs(du) > 1e-15) {
    Real l0 = -h0 / du, l1 = (f.length - h0) / du;
    if (l0 > l1) std::swap(l0, l1);
    lo = std::max(lo, l0);
    hi = std::min(hi, l1);
  } else if (h0 < 0 || h0 > f.length) {
    return false;
  }
  if (lo > hi) return false;
  auto q = [&](Real l) { return (A * l + B) * l + C; };
  if (q(lo) <= 0 || q(hi) <= 0) return true;
  if (A > 0) {
    const Real vertex = -B / (2 * A);
    return vertex > lo && vertex < hi && q(vertex) <= 0;
  }
  return false;
}

int model_frusta(const Phi& phi, Frustum out[capacity::kSections - 1]) {
  const LimbGeometry<Real> g = limb_geometry(phi, kPerson);
  Real radii[capacity::kSections];
  section_radii(phi, radii);
  Vec3 centres[capacity::kSections];
  for (int i = 0; i < capacity::kSections; ++i) {
    const limb_model::Section& s = limb_model::kSections[i];
    const bool hand = s.segment == limb_model::Segment::kHand;
    centres[i] = (hand ? g.p2 : g.p1) + (hand ? g.hand_axis : g.forearm_axis) *
                                            (s.fraction * (hand ? kPerson.hand_length : kPerson.forearm_length));
  }
  for (int i = 0; i + 1 < capacity::kSections; ++i) {
    const Vec3 axis = centres[i + 1] - centres[i];
    out[i] = Frustum{centres[i], axis.normalized(), axis.norm(), radii[i], radii[i + 1]};
  }
  return capacity::kSections - 1;
}

bool pixel_hits(const Camera& camera, const Frustum* frusta, int n, const Vec2& pixel) {
  Vec3 ray;
  if (!camera.pixel_to_ray(pixel, &ray)) return false;
  const Vec3 d = camera.R().transpose() * ray;
  const Vec3 o = camera.center_world();
  for (int i = 0; i < n; ++i) {
    if (ray_hits(frusta[i], o, d)) return true;
  }
  return false;
}

struct Errors {
  std::vector<Real> values;  // |distance| along the normal to the exact silhouette, px
  Real percentile(Real p) {
    std::sort(values.begin(), values.end());
    return values[static_cast<std::size_t>(p * (values.size() - 1))];
  }
};

// Along each sample's normal, where the exact silhouette is (inside at -window, outside at
// +window, then bisection). Samples whose normal line does not cross it exactly once that way
// (the elbow ends, where the upper arm would continue, and places where other parts overlap)
// are left out and counted.
// Errors go to forearm[] or hand[] by the nearest control point (0-2 and 10-12 are forearm).
void measure(const Phi& phi, const Camera& camera, const LimbContour& contour, Errors* forearm, Errors* hand,
             int* skipped) {
  static CameraContour out;
  if (contour.compute(phi, camera, out) != Status::kOk) return;
  Frustum frusta[capacity::kSections - 1];
  const int n = model_frusta(phi, frusta);
  const Real window = 12;
  for (int k = 2; k + 2 < out.sample_count; ++k) {
    const ContourSample& s = out.samples[k];
    if (!s.valid) continue;
    Real lo = -window, hi = window;
    if (!pixel_hits(camera, frusta, n, s.point + lo * s.normal) || pixel_hits(camera, frusta, n, s.point + hi * s.normal)) {
      ++*skipped;
      continue;
    }
    for (int i = 0; i < 22; ++i) {  // 24 px / 2^22 = 6e-6 px: far below any error measured
      const Real mid = 0.5 * (lo + hi);
      (pixel_hits(camera, frusta, n, s.point + mid * s.normal) ? lo : hi) = mid;
    }
    int nearest = 0;
    for (int c = 1; c < capacity::kOutlinePoints; ++c) {
      if ((out.control_points[c] - s.point).norm() < (out.control_points[nearest] - s.point).norm()) nearest = c;
    }
    const bool on_forearm = nearest <= 2 || nearest >= capacity::kOutlinePoints - 3;
    (on_forearm ? forearm : hand)->values.push_back(std::abs(0.5 * (lo + hi)));
  }
}

Phi make_phi(std::mt19937& rng, Real max_bend) {
  Phi phi;
  const Real a1 = uniform(rng, -0.5, 0.5), b1 = uniform(rng, -0.6, 0.6);
  phi << uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1), a1, b1,
      a1 + uniform(rng, -max_bend, max_bend), b1 + uniform(rng, -max_bend, max_bend), uniform(rng, 0.035, 0.055),
      uniform(rng, 0.035, 0.05);
  return phi;
}

void make_rig(Camera cameras[3], Real distance) {
  const Vec3 target(0.2, 0, 0);
  const Vec3 directions[3] = {Vec3(0, -1, 0.43).normalized(), Vec3(-0.75, -0.7, 0.5).normalized(),
                              Vec3(0.8, -0.6, 0.35).normalized()};
  for (int c = 0; c < 3; ++c) {
    Message error;
    CHECK(ok(cameras[c].init(left_intrinsics(), look_at(target + distance * directions[c], target), error)));
  }
}

}  // namespace

TEST_GROUP(Silhouette){};

TEST(Silhouette, RayCasterFindsAKnownCylinderEdge) {
  // A cylinder of radius 0.05 along x, camera 1 m above: its edge is where the view ray is tangent,
  // at angle asin(0.05 / 1) from the axis direction, i.e. 500 * tan(asin(0.05)) px from the centre.
  Frustum f{Vec3(-0.5, 0, 0), Vec3(1, 0, 0), 1.0, 0.05, 0.05};
  const CameraIntrinsics in = vga_pinhole();
  Mat3 R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Camera camera;
  Message error;
  CHECK(ok(camera.init(in, pose(R, -R * Vec3(0, 0, 1)), error)));
  Real lo = 0, hi = 100;
  for (int i = 0; i < 60; ++i) {
    const Real mid = 0.5 * (lo + hi);
    (pixel_hits(camera, &f, 1, Vec2(319.5, 239.5 + mid)) ? lo : hi) = mid;
  }
  DOUBLES_EQUAL(500 * std::tan(std::asin(0.05)), lo, 1e-9);
}

TEST(Silhouette, ContourFollowsTheExactSilhouette) {
  const LimbContour contour = [] {
    LimbContour c;
    Message error;
    CHECK(ok(c.configure(kPerson, 48, error)));
    return c;
  }();
  std::mt19937 rng(41);
  for (Real distance : {1.5, 0.8}) {
    Camera cameras[3];
    make_rig(cameras, distance);
    Errors forearm, hand;
    int skipped = 0;
    for (int trial = 0; trial < 15; ++trial) {
      const Phi phi = make_phi(rng, 0.25);
      for (const Camera& camera : cameras) measure(phi, camera, contour, &forearm, &hand, &skipped);
    }
    CHECK(forearm.values.size() > 600 && hand.values.size() > 600);
    const Real f50 = forearm.percentile(0.5), f90 = forearm.percentile(0.9);
    const Real h50 = hand.percentile(0.5), h90 = hand.percentile(0.9);
    UT_PRINT(StringFromFormat("camera distance %.1f m, %d samples measured, %d skipped: |error| forearm median "
                              "%.3f px, 90%% %.3f px; hand median %.3f px, 90%% %.3f px",
                              distance, static_cast<int>(forearm.values.size() + hand.values.size()), skipped, f50,
                              f90, h50, h90)
                 .asCharString());
    // Bounds above what was measured (docs/geometry.md has the figures). On the forearm the
    // planar cut and the curve are within a fraction of a pixel. On the hand the control points
    // themselves are within about 0.1 px at r4 and r5, but the Akima curve, run on x(s) and y(s)
    // separately, bulges out by one to two pixels between them, next to the wrist step and the
    // fingertip. A wrong side, offset or radius would be off by many pixels everywhere.
    CHECK(f50 < 0.3);
    CHECK(f90 < 1.5);
    CHECK(h50 < 2.5);
    CHECK(h90 < 6.0);
  }
}
