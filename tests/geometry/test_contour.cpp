// The per-camera contour: control points of a hand-computed view, the curve's ends and outward
// normals, sample Jacobians against central differences at many random poses through a distorting
// camera, degenerate geometry returning a status (never NaN), and no heap for three cameras.
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <random>

#include "geometry_fixtures.hpp"
#include "moccd/angles.hpp"
#include "heap_counter.hpp"
#include "moccd/contour.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

namespace {

// A camera at `center` looking straight down (-z), image u along world +x, v along world -y.
Camera downward_camera(const Vec3& center, const CameraIntrinsics& in = vga_pinhole()) {
  Mat3 R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  Camera camera;
  Message error;
  CHECK_TEXT(ok(camera.init(in, pose(R, -R * center), error)), error.c_str());
  return camera;
}

LimbContour make_contour(int samples, HandOutline outline = HandOutline::kPaper) {
  LimbContour contour;
  Message error;
  CHECK_TEXT(ok(contour.configure(kPerson, samples, outline, error)), error.c_str());
  CHECK(contour.outline() == outline);
  return contour;
}

// Whether p is inside a polygon of n points closed from the last back to the first, by the
// non-zero winding rule: where the outline curls over itself (hand across forearm) the doubly
// covered region is inside the silhouette too, which the even-odd rule would call outside.
bool inside_polygon(const Vec2* polygon, int n, const Vec2& p) {
  int winding = 0;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = polygon[j];
    const Vec2& b = polygon[i];
    const Real side = (b(0) - a(0)) * (p(1) - a(1)) - (p(0) - a(0)) * (b(1) - a(1));
    if (a(1) <= p(1) && b(1) > p(1) && side > 0) ++winding;
    if (a(1) > p(1) && b(1) <= p(1) && side < 0) --winding;
  }
  return winding != 0;
}

// Three cameras about 1.5 m from the limb's workspace, as on the sensor head, with the real
// calibration's distortion.
void make_rig(Camera cameras[3]) {
  const Vec3 target(0.2, 0, 0);
  const Vec3 centers[3] = {Vec3(0.2, -1.4, 0.6), Vec3(-0.9, -1.0, 0.7), Vec3(1.3, -1.0, 0.5)};
  for (int c = 0; c < 3; ++c) {
    Message error;
    CHECK_TEXT(ok(cameras[c].init(left_intrinsics(), look_at(centers[c], target), error)), error.c_str());
  }
}

Phi random_phi(std::mt19937& rng) {
  return make_phi(Vec3(uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1)),
                  uniform(rng, -0.5, 0.5), uniform(rng, -0.6, 0.6), uniform(rng, -0.7, 0.7), uniform(rng, -0.9, 0.9),
                  uniform(rng, 0.035, 0.055), uniform(rng, 0.035, 0.05));
}

}  // namespace

TEST_GROUP(Contour){};

TEST(Contour, ConfigureValidates) {
  LimbContour contour;
  Message error;
  CHECK(contour.configure(kPerson, 1, error) == Status::kInvalidArgument);
  CHECK(contour.configure(kPerson, capacity::kMaxSamplePoints + 1, error) == Status::kInvalidArgument);
  CHECK(contour.configure(PersonDimensions{0.27, -0.1}, 40, error) == Status::kInvalidArgument);
  CHECK(contour.configure(PersonDimensions{std::nan(""), 0.19}, 40, error) == Status::kInvalidArgument);
  CHECK(contour.configure(kPerson, capacity::kMaxSamplePoints, error) == Status::kOk);
}

TEST(Contour, ControlPointsOfALimbSeenFromAbove) {
  // Limb along +x in the plane z = 0, camera 1 m above the wrist: pinhole projection by hand,
  // u = 319.5 + 500 (X - 0.27), v = 239.5 - 500 Y.
  const Phi phi = make_phi(Vec3::Zero(), 0, 0, 0, 0, 0.05, 0.04);
  const Camera camera = downward_camera(Vec3(0.27, 0, 1));
  const LimbContour contour = make_contour(60);
  CameraContour out;
  CHECK(contour.compute(phi, camera, out) == Status::kOk);
  Vec3 outline[capacity::kOutlinePoints];
  CHECK(contour.outline_3d(phi, camera.center_world(), outline) == Status::kOk);
  for (int i = 0; i < capacity::kOutlinePoints; ++i) {
    const Vec2 expected(319.5 + 500 * (outline[i](0) - 0.27), 239.5 - 500 * outline[i](1));
    CHECK((out.control_points[i] - expected).norm() < 1e-12);
  }
  // Side A (y = -r1 at the elbow) is at v = 239.5 + 25.
  DOUBLES_EQUAL(239.5 + 25, out.control_points[0](1), 1e-12);
  LONGS_EQUAL(60, out.sample_count);
  // The curve interpolates: its ends are the first and last control points.
  CHECK((out.samples[0].point - out.control_points[0]).norm() < 1e-12);
  CHECK((out.samples[59].point - out.control_points[12]).norm() < 1e-9);
  DOUBLES_EQUAL(0, out.samples[0].arc_length, 0);
  DOUBLES_EQUAL(out.length_px, out.samples[59].arc_length, 1e-9);
  // Length: at least the chords' sum over the straight sides (the polygon's perimeter minus the
  // open elbow gap is exactly the chord sum).
  Real chords = 0;
  for (int i = 1; i < capacity::kOutlinePoints; ++i) chords += (out.control_points[i] - out.control_points[i - 1]).norm();
  DOUBLES_EQUAL(chords, out.length_px, 1e-9);
  // Outward normals: at the elbow end of side A it points to +v (away from the axis at v = 239.5),
  // at the elbow end of side B to -v.
  CHECK(out.samples[0].normal(1) > 0.99);
  CHECK(out.samples[59].normal(1) < -0.99);
  for (int k = 0; k < 60; ++k) {
    DOUBLES_EQUAL(1, out.samples[k].normal.norm(), 1e-12);
    CHECK(out.samples[k].valid);
  }
  // The two samples either side of the fingertip (u = 319.5 + 95) mirror each other: their
  // normals sum to +u.
  const Vec2 tip_normal = out.samples[29].normal + out.samples[30].normal;
  CHECK(out.samples[29].point(0) > 410 && out.samples[30].point(0) > 410);
  CHECK(tip_normal.normalized()(0) > 1 - 1e-12);
  // Width across the limb: 2 r1 500 / 1 m = 50 px at both elbow ends; never wider than the
  // widest section, 2 * 1.1 r4 * 500 = 44 px on the hand; below the finger section's 26 px next
  // to the tip, and mirrored on the two sides.
  DOUBLES_EQUAL(50, out.samples[0].width_px, 1e-9);
  DOUBLES_EQUAL(50, out.samples[59].width_px, 1e-9);
  for (int k = 0; k < 60; ++k) {
    CHECK(out.samples[k].width_px >= 0 && out.samples[k].width_px <= 50 + 1e-9);
    DOUBLES_EQUAL(out.samples[k].width_px, out.samples[59 - k].width_px, 0.5);
  }
  CHECK(out.samples[29].width_px < 26 && out.samples[30].width_px < 26);
}

// Normals of the samples of 50 random poses seen by the three cameras, against the silhouette
// (the curve itself, densely sampled, closed across the elbow, non-zero winding): half a pixel
// along the normal should be outside it, half a pixel against it inside.
struct NormalCheck {
  int checked = 0;
  int right = 0;     // both hold
  int reversed = 0;  // neither holds: the normal faces the limb's inside
  int covered = 0;   // inward inside, outward inside too: another part of the limb lies beyond
  int thin = 0;      // outward outside, inward outside too: within half a pixel of a corner
};

static NormalCheck check_normals(Real max_bend, std::uint32_t seed) {
  Camera cameras[3];
  make_rig(cameras);
  const LimbContour dense = make_contour(capacity::kMaxSamplePoints);
  const LimbContour contour = make_contour(37);
  std::mt19937 rng(seed);
  NormalCheck result;
  static CameraContour outline, out;
  Vec2 polygon[capacity::kMaxSamplePoints];
  for (int trial = 0; trial < 50; ++trial) {
    Phi phi = random_phi(rng);
    phi(kAlpha2) = phi(kAlpha1) + uniform(rng, -max_bend, max_bend);
    phi(kBeta2) = phi(kBeta1) + uniform(rng, -max_bend, max_bend);
    for (const Camera& camera : cameras) {
      if (contour.compute(phi, camera, out) != Status::kOk) continue;
      CHECK(dense.compute(phi, camera, outline) == Status::kOk);
      for (int k = 0; k < outline.sample_count; ++k) polygon[k] = outline.samples[k].point;
      for (int k = 1; k + 1 < out.sample_count; ++k) {
        const ContourSample& s = out.samples[k];
        if (!s.valid) continue;
        const bool outside = !inside_polygon(polygon, outline.sample_count, s.point + 0.5 * s.normal);
        const bool inside = inside_polygon(polygon, outline.sample_count, s.point - 0.5 * s.normal);
        ++result.checked;
        if (outside && inside) ++result.right;
        if (!outside && !inside) ++result.reversed;
        if (!outside && inside) ++result.covered;
        if (outside && !inside) ++result.thin;
      }
    }
  }
  return result;
}

TEST(Contour, NormalsPointOutOfTheSilhouette) {
  // Hand angles within 0.25 rad (a wrist bent up to about 20 degrees) and within 0.8 rad (up to
  // about 60 degrees) of the forearm's.
  for (Real max_bend : {0.25, 0.8}) {
    const NormalCheck c = check_normals(max_bend, max_bend < 0.5 ? 17 : 18);
    CHECK(c.checked > 4000);
    UT_PRINT(StringFromFormat("hand angles within %.2f rad: %d samples, right %d, reversed %d, covered by another "
                              "part %d, at a thin corner %d",
                              max_bend, c.checked, c.right, c.reversed, c.covered, c.thin)
                 .asCharString());
    // A reversed normal would send the fit the wrong way: about one in several thousand, at
    // the most contorted poses (measured 0 and 1 with these seeds).
    CHECK(c.reversed <= c.checked / 1000);
    // Where hand and forearm overlap in the image the outline curls over itself; beyond those
    // samples lies the other part of the limb (an occlusion edge rather than the silhouette).
    // Measured 0.6 % and 2.8 % of samples with these seeds.
    CHECK(c.covered <= c.checked / 20);
    CHECK(c.thin <= c.checked / 100);
  }
}

namespace {

// Samples whose dual-number Jacobian was compared with central differences, over random poses.
int check_sample_jacobians(HandOutline outline) {
  Camera cameras[3];
  make_rig(cameras);
  const LimbContour contour = make_contour(40, outline);
  std::mt19937 rng(23);
  int checked = 0;
  CameraContour out, plus, minus;
  for (int trial = 0; trial < 20; ++trial) {
    const Phi phi = random_phi(rng);
    for (const Camera& camera : cameras) {
      if (contour.compute(phi, camera, out) != Status::kOk) continue;
      Mat2x9 numeric[capacity::kMaxSamplePoints];
      bool usable = true;
      const Real h = 1e-7;
      for (int j = 0; j < kPhiDim && usable; ++j) {
        Phi a = phi, b = phi;
        a(j) += h;
        b(j) -= h;
        usable = contour.compute(a, camera, plus) == Status::kOk && contour.compute(b, camera, minus) == Status::kOk;
        for (int k = 0; usable && k < out.sample_count; ++k) {
          numeric[k].col(j) = (plus.samples[k].point - minus.samples[k].point) / (2 * h);
        }
      }
      if (!usable) continue;
      for (int k = 0; k < out.sample_count; ++k) {
        const Mat2x9& J = out.samples[k].jacobian;
        // Entries reach thousands of px per unit of phi. A sample crossing a knot sees a jump in
        // the cubic's second derivative, which limits central differences to O(h) there: 1e-5
        // relative is far above that and far below any error in the chain rule.
        CHECK((numeric[k] - J).norm() <= 1e-5 * (1 + J.norm()));
        ++checked;
      }
    }
  }
  return checked;
}

}  // namespace

TEST(Contour, SampleJacobiansMatchCentralDifferences) { CHECK(check_sample_jacobians(HandOutline::kPaper) > 1800); }

TEST(Contour, SampleJacobiansMatchCentralDifferencesWithThePointingHand) {
  CHECK(check_sample_jacobians(HandOutline::kPointing) > 1800);
}

TEST(Contour, ThePointingHandIsOneFingerWidePastTheKnuckles) {
  // The limb seen from above as in ControlPointsOfALimbSeenFromAbove (500 px per metre): the
  // section past the knuckles is 2 x 0.9 cm = 9 px across instead of the paper's 2 x 2.6 cm.
  const Phi phi = make_phi(Vec3::Zero(), 0, 0, 0, 0, 0.05, 0.04);
  const Camera camera = downward_camera(Vec3(0.27, 0, 1));
  CameraContour paper, pointing;
  CHECK(make_contour(60).compute(phi, camera, paper) == Status::kOk);
  CHECK(make_contour(60, HandOutline::kPointing).compute(phi, camera, pointing) == Status::kOk);
  DOUBLES_EQUAL(26, (paper.control_points[7] - paper.control_points[5]).norm(), 1e-9);
  DOUBLES_EQUAL(9, (pointing.control_points[7] - pointing.control_points[5]).norm(), 1e-9);
  DOUBLES_EQUAL(319.5 + 500 * 0.65 * 0.19, pointing.control_points[5](0), 1e-9);
  CHECK((paper.control_points[4] - pointing.control_points[4]).norm() < 1e-12);
}

TEST(Contour, FirstSampleJacobianIsTheChainRule) {
  // Sample 0 is control point 0 (the elbow, side A): its Jacobian is d pixel / d X times d X / d phi.
  const Camera camera = downward_camera(Vec3(0.3, 0.1, 1.2), left_intrinsics());
  const LimbContour contour = make_contour(20);
  const Phi phi = make_phi(Vec3(0.05, 0.02, 0.1), 0.1, 0.2, -0.1, 0.4, 0.05, 0.04);
  CameraContour out;
  CHECK(contour.compute(phi, camera, out) == Status::kOk);
  // d X / d phi of the outline point by central differences of outline_3d.
  Mat3x9 dX;
  const Real h = 1e-7;
  for (int j = 0; j < kPhiDim; ++j) {
    Phi a = phi, b = phi;
    a(j) += h;
    b(j) -= h;
    Vec3 oa[capacity::kOutlinePoints], ob[capacity::kOutlinePoints];
    CHECK(contour.outline_3d(a, camera.center_world(), oa) == Status::kOk);
    CHECK(contour.outline_3d(b, camera.center_world(), ob) == Status::kOk);
    dX.col(j) = (oa[0] - ob[0]) / (2 * h);
  }
  Vec3 outline[capacity::kOutlinePoints];
  CHECK(contour.outline_3d(phi, camera.center_world(), outline) == Status::kOk);
  Vec2 pixel;
  Mat23 dpixel;
  CHECK(camera.project(outline[0], &pixel, &dpixel) == Projection::kOk);
  CHECK((pixel - out.samples[0].point).norm() < 1e-12);
  const Mat2x9 chain = dpixel * dX;
  CHECK((chain - out.samples[0].jacobian).norm() <= 1e-6 * (1 + chain.norm()));
}

TEST(Contour, DegenerateGeometryReturnsAStatus) {
  const LimbContour contour = make_contour(40);
  CameraContour out;
  // Forearm and hand pointing straight at a camera above them (limb along -z below it).
  const Phi vertical = make_phi(Vec3(0, 0, 0), kPi / 2, 0, kPi / 2, 0, 0.05, 0.04);
  CHECK(contour.compute(vertical, downward_camera(Vec3(0, 0, 1)), out) == Status::kDegenerate);
  CHECK(out.status == Status::kDegenerate);
  LONGS_EQUAL(0, out.sample_count);
  // The elbow behind a camera that sits over the forearm looking along it toward the hand.
  const Phi along_x = make_phi(Vec3::Zero(), 0, 0, 0, 0, 0.05, 0.04);
  Mat3 R;  // optical axis +x, image u along -y... any right-handed frame with z = world +x
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  Camera forward;
  Message error;
  const Vec3 center(0.1, 0, 0.3);
  CHECK(ok(forward.init(vga_pinhole(), pose(R, -R * center), error)));
  CHECK(contour.compute(along_x, forward, out) == Status::kDegenerate);
  // Zero radius.
  CHECK(contour.compute(make_phi(Vec3::Zero(), 0, 0, 0, 0, 0, 0.04), downward_camera(Vec3(0.27, 0, 1)), out) ==
        Status::kDegenerate);
  // Non-finite phi.
  Phi nan_phi = along_x;
  nan_phi(kAlpha2) = std::nan("");
  CHECK(contour.compute(nan_phi, downward_camera(Vec3(0.27, 0, 1)), out) == Status::kInvalidArgument);
  CHECK(contour.compute(along_x, Camera(), out) == Status::kInvalidArgument);
  CHECK(LimbContour().compute(along_x, downward_camera(Vec3(0.27, 0, 1)), out) == Status::kInvalidArgument);
  LONGS_EQUAL(0, out.sample_count);
  // Nearly pointing at the camera (0.001 degrees off the line of sight), still caught.
  const Real tilt = kPi / 2 - 1.7e-5;
  const Phi nearly = make_phi(Vec3(0, 0, 0), tilt, 0, tilt, 0, 0.05, 0.04);
  CHECK(contour.compute(nearly, downward_camera(Vec3(0, 0, 1)), out) == Status::kDegenerate);
}

TEST(Contour, LimbOutsideTheImageIsMissingWithInvalidSamples) {
  const LimbContour contour = make_contour(30);
  CameraContour out;
  // The limb beside a camera 2 m above: in front of it and projected off the sensor (u from
  // 319.5 + 350 to 319.5 + 465), yet within the valid radius (normalised radius 0.93 < 1.2).
  const Phi phi = make_phi(Vec3(1.4, 0.0, 0), 0, 0, 0, 0, 0.05, 0.04);
  CHECK(contour.compute(phi, downward_camera(Vec3(0, 0, 2)), out) == Status::kMissing);
  LONGS_EQUAL(30, out.sample_count);
  for (int k = 0; k < 30; ++k) {
    CHECK_FALSE(out.samples[k].valid);
    CHECK(out.samples[k].point.allFinite());
  }
  // Partly visible (u from 519.5 to 779.5): kOk, with the samples off the sensor marked invalid.
  const Phi partial = make_phi(Vec3(0.4, 0.0, 0), 0, 0, 0, 0, 0.05, 0.04);
  CHECK(contour.compute(partial, downward_camera(Vec3(0, 0, 1)), out) == Status::kOk);
  int valid = 0;
  for (int k = 0; k < 30; ++k) valid += out.samples[k].valid ? 1 : 0;
  CHECK(valid > 0 && valid < 30);
  // Far off-axis, beyond the valid radius of a pinhole (1.5 corner radii): kMissing, no samples.
  const Phi far = make_phi(Vec3(3.0, 0.0, 0), 0, 0, 0, 0, 0.05, 0.04);
  CHECK(contour.compute(far, downward_camera(Vec3(0, 0, 1)), out) == Status::kMissing);
  LONGS_EQUAL(0, out.sample_count);
}

TEST(Contour, ComputeDoesNotAllocateForThreeCameras) {
  Camera cameras[3];
  make_rig(cameras);
  const LimbContour contour = make_contour(capacity::kMaxSamplePoints);
  static CameraContour out[3];
  std::mt19937 rng(99);
  Phi phis[50];
  for (Phi& phi : phis) phi = random_phi(rng);
  Real sum = 0;
  int computed = 0;
  HeapCounter heap;
  for (int i = 0; i < 100; ++i) {
    for (int c = 0; c < 3; ++c) {
      if (contour.compute(phis[i % 50], cameras[c], out[c]) == Status::kOk) {
        sum += out[c].samples[7].jacobian(1, 4);
        ++computed;
      }
    }
  }
  LONGS_EQUAL(0, heap.allocations());
  CHECK(computed > 250);
  CHECK(std::isfinite(sum));
}
