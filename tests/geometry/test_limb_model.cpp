// The limb model (paper Eq. 5 to 7 with dataset-format.md's convention): limb points on
// hand-computed poses, their Jacobians against central differences, the radii, and the 3D outline
// of a limb along a world axis at exactly known positions.
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "geometry_fixtures.hpp"
#include "moccd/angles.hpp"
#include "moccd/limb_model.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

namespace {

void check_vec(const Vec3& expected, const Vec3& actual, Real tolerance) {
  CHECK_TEXT((expected - actual).norm() <= tolerance, "vectors differ");
}

Phi random_phi(std::mt19937& rng) {
  return make_phi(Vec3(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3)),
                  uniform(rng, -1.5, 1.5), uniform(rng, -3, 3), uniform(rng, -1.5, 1.5), uniform(rng, -3, 3),
                  uniform(rng, 0.035, 0.055), uniform(rng, 0.035, 0.05));
}

}  // namespace

TEST_GROUP(LimbModel){};

TEST(LimbModel, PointsOnAxisAlignedPoses) {
  const Vec3 p1(0.1, -0.2, 1.0);
  // Both angles zero: the limb runs along world +x.
  LimbPoints p = limb_points(make_phi(p1, 0, 0, 0, 0, 0.045, 0.04), kPerson);
  check_vec(p1, p.p1, 0);
  check_vec(p1 + Vec3(0.27, 0, 0), p.p2, 1e-15);
  check_vec(p1 + Vec3(0.46, 0, 0), p.p3, 1e-15);
  // beta = 90 degrees turns +x into +y (right-handed about Z); alpha = 90 degrees turns +x into
  // -z (right-handed about Y); alpha2 is absolute, not relative to the forearm.
  p = limb_points(make_phi(p1, 0, kPi / 2, kPi / 2, 0, 0.045, 0.04), kPerson);
  check_vec(p1 + Vec3(0, 0.27, 0), p.p2, 1e-15);
  check_vec(p.p2 + Vec3(0, 0, -0.19), p.p3, 1e-15);
  // Rz(beta) Ry(alpha) x = (cos b cos a, sin b cos a, -sin a).
  const Real a = 0.3, b = -1.1;
  p = limb_points(make_phi(p1, a, b, 0, 0, 0.045, 0.04), kPerson);
  check_vec(p1 + 0.27 * Vec3(std::cos(b) * std::cos(a), std::sin(b) * std::cos(a), -std::sin(a)), p.p2, 1e-15);
}

TEST(LimbModel, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Phi phi = random_phi(rng);
    Mat3x9 J2, J3;
    const LimbPoints p = limb_points(phi, kPerson, &J2, &J3);
    const LimbPoints plain = limb_points(phi, kPerson);
    CHECK((p.p3 - plain.p3).norm() == 0);
    const Real h = 1e-6;
    for (int j = 0; j < kPhiDim; ++j) {
      Phi plus = phi, minus = phi;
      plus(j) += h;
      minus(j) -= h;
      const LimbPoints a = limb_points(plus, kPerson), b = limb_points(minus, kPerson);
      // Entries are at most 0.46 m/rad; central differences are exact to h^2 ~ 1e-12 plus rounding
      // 1e-16 / 1e-6 = 1e-10.
      CHECK(((a.p2 - b.p2) / (2 * h) - J2.col(j)).norm() < 1e-8);
      CHECK(((a.p3 - b.p3) / (2 * h) - J3.col(j)).norm() < 1e-8);
    }
  }
}

TEST(LimbModel, RadiiFollowEquation7) {
  const Phi phi = make_phi(Vec3::Zero(), 0, 0, 0, 0, 0.05, 0.04);
  Real radii[capacity::kSections];
  section_radii(phi, radii);
  DOUBLES_EQUAL(0.05, radii[0], 0);
  DOUBLES_EQUAL(0.04, radii[1], 1e-17);
  DOUBLES_EQUAL(0.0325, radii[2], 1e-17);
  DOUBLES_EQUAL(0.04, radii[3], 0);
  DOUBLES_EQUAL(0.044, radii[4], 1e-17);
  DOUBLES_EQUAL(0.026, radii[5], 0);
  DOUBLES_EQUAL(0.0, radii[6], 0);
}

TEST(LimbModel, OutlineOfALimbAlongXSeenFromAbove) {
  // Limb along +x from the origin, camera 1 m above the wrist: the line of sight is -z, so the
  // outline direction is (-z) x (+x) = -y: side A at -r in y, side B at +r, all in the plane z = 0.
  const Real r1 = 0.05, r4 = 0.04;
  const Phi phi = make_phi(Vec3::Zero(), 0, 0, 0, 0, r1, r4);
  Vec3 out[capacity::kOutlinePoints];
  CHECK(limb_outline(phi, kPerson, Vec3(0.27, 0, 1), out) == Status::kOk);
  const Real lf = 0.27, lh = 0.19;
  const Vec3 expected_a[6] = {Vec3(0, -r1, 0),          Vec3(0.5 * lf, -0.8 * r1, 0),
                              Vec3(0.9 * lf, -0.65 * r1, 0), Vec3(lf, -r4, 0),
                              Vec3(lf + 0.55 * lh, -1.1 * r4, 0), Vec3(lf + 0.8 * lh, -0.026, 0)};
  for (int i = 0; i < 6; ++i) {
    check_vec(expected_a[i], out[i], 1e-16);
    const Vec3 mirrored(expected_a[i](0), -expected_a[i](1), 0);
    check_vec(mirrored, out[12 - i], 1e-16);
  }
  check_vec(Vec3(lf + lh, 0, 0), out[6], 1e-16);
}

TEST(LimbModel, ThePointingOutlineIsOneFingerPastTheKnuckles) {
  // The same limb as above with the pointing hand: everything up to the knuckles as the paper's,
  // then the index finger, 0.9 cm at 0.65 of the hand, and the same fingertip.
  const Real r1 = 0.05, r4 = 0.04;
  const Phi phi = make_phi(Vec3::Zero(), 0, 0, 0, 0, r1, r4);
  Vec3 paper[capacity::kOutlinePoints], pointing[capacity::kOutlinePoints];
  CHECK(limb_outline(phi, kPerson, Vec3(0.27, 0, 1), paper) == Status::kOk);
  CHECK(limb_outline(phi, kPerson, Vec3(0.27, 0, 1), pointing, HandOutline::kPointing) == Status::kOk);
  const Real lf = 0.27, lh = 0.19;
  for (int i = 0; i < 5; ++i) {
    check_vec(paper[i], pointing[i], 0);
    check_vec(paper[12 - i], pointing[12 - i], 0);
  }
  check_vec(Vec3(lf + 0.65 * lh, -0.009, 0), pointing[5], 1e-16);
  check_vec(Vec3(lf + 0.65 * lh, 0.009, 0), pointing[7], 1e-16);
  check_vec(paper[6], pointing[6], 0);
  Real radii[capacity::kSections];
  section_radii(phi, radii, HandOutline::kPointing);
  DOUBLES_EQUAL(0.044, radii[4], 1e-17);
  DOUBLES_EQUAL(0.009, radii[5], 0);
  STRCMP_EQUAL("pointing", hand_outline_name(HandOutline::kPointing));
  STRCMP_EQUAL("paper", hand_outline_name(HandOutline::kPaper));
}

TEST(LimbModel, HandSectionsUseTheHandAxis) {
  // Forearm along +x, hand bent 90 degrees to +y; camera above the wrist. Hand outline direction
  // is (-z) x (+y) = +x: side A of the hand at +x of its axis.
  const Phi phi = make_phi(Vec3::Zero(), 0, 0, 0, kPi / 2, 0.05, 0.04);
  Vec3 out[capacity::kOutlinePoints];
  CHECK(limb_outline(phi, kPerson, Vec3(0.27, 0, 1), out) == Status::kOk);
  check_vec(Vec3(0.27 + 0.04, 0, 0), out[3], 1e-16);
  check_vec(Vec3(0.27 + 0.044, 0.55 * 0.19, 0), out[4], 1e-16);
  check_vec(Vec3(0.27 - 0.026, 0.8 * 0.19, 0), out[7], 1e-16);
  check_vec(Vec3(0.27, 0.19, 0), out[6], 1e-16);
  // The forearm sections are unchanged by the hand.
  check_vec(Vec3(0.9 * 0.27, -0.65 * 0.05, 0), out[2], 1e-16);
}

TEST(LimbModel, OutlineDegeneratesWhenASegmentPointsAtTheCamera) {
  const Phi phi = make_phi(Vec3::Zero(), 0, 0, 0, 0, 0.05, 0.04);
  Vec3 out[capacity::kOutlinePoints];
  // Camera on the axis, beyond the fingertip: both segments point at it.
  CHECK(limb_outline(phi, kPerson, Vec3(1.5, 0, 0), out) == Status::kDegenerate);
  // Only the hand points at the camera (forearm along x, hand along z, camera above the hand).
  const Phi bent = make_phi(Vec3::Zero(), 0, 0, -kPi / 2, 0, 0.05, 0.04);
  CHECK(limb_outline(bent, kPerson, Vec3(0.27, 0, 1), out) == Status::kDegenerate);
  // Camera at the wrist.
  CHECK(limb_outline(phi, kPerson, Vec3(0.27, 0, 0), out) == Status::kDegenerate);
  // Non-positive radii.
  const Phi flat = make_phi(Vec3::Zero(), 0, 0, 0, 0, 0.0, 0.04);
  CHECK(limb_outline(flat, kPerson, Vec3(0.27, 0, 1), out) == Status::kDegenerate);
  const Phi negative = make_phi(Vec3::Zero(), 0, 0, 0, 0, 0.05, -0.01);
  CHECK(limb_outline(negative, kPerson, Vec3(0.27, 0, 1), out) == Status::kDegenerate);
}

TEST(LimbModel, WristBendIsTheAngleBetweenTheAxes) {
  const Vec3 p1(0.1, -0.2, 1.0);
  DOUBLES_EQUAL(0, wrist_bend(make_phi(p1, 0.4, -1.0, 0.4, -1.0, 0.045, 0.04)), 1e-12);
  DOUBLES_EQUAL(kPi / 2, wrist_bend(make_phi(p1, 0, 0, kPi / 2, 0, 0.045, 0.04)), 1e-12);
  DOUBLES_EQUAL(0.7, wrist_bend(make_phi(p1, 0, 0.2, 0, 0.9, 0.045, 0.04)), 1e-12);
}

// Beyond the limit the hand turns towards the forearm in their common plane to exactly the limit;
// the forearm, p1 and the radii stay; within the limit nothing changes.
TEST(LimbModel, LimitWristBendTurnsTheHandInItsPlane) {
  std::mt19937 rng(11);
  const Real limit = 1.2;
  int limited = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Phi before = random_phi(rng);
    Phi after = before;
    const bool changed = limit_wrist_bend(after, limit);
    CHECK_EQUAL(wrist_bend(before) > limit, changed);
    for (int i : {kP1x, kP1y, kP1z, kAlpha1, kBeta1, kR1, kR4}) DOUBLES_EQUAL(before(i), after(i), 0);
    if (!changed) {
      CHECK(after == before);
      continue;
    }
    ++limited;
    DOUBLES_EQUAL(limit, wrist_bend(after), 1e-9);
    const Vec3 forearm = limb_direction(before(kAlpha1), before(kBeta1));
    const Vec3 hand_before = limb_direction(before(kAlpha2), before(kBeta2));
    const Vec3 hand_after = limb_direction(after(kAlpha2), after(kBeta2));
    // Same plane, same side of the forearm.
    DOUBLES_EQUAL(0, hand_after.dot(forearm.cross(hand_before).normalized()), 1e-9);
    CHECK(hand_after.dot(hand_before - hand_before.dot(forearm) * forearm) > 0);
  }
  CHECK(limited > 100);  // the random poses bend beyond the limit often enough to test it
}

TEST(LimbModel, LimitWristBendOfAHandFoldedStraightBack) {
  Phi phi = make_phi(Vec3(0, 0, 1), 0, 0, 0, kPi, 0.045, 0.04);  // hand along -x
  DOUBLES_EQUAL(kPi, wrist_bend(phi), 1e-12);
  CHECK(limit_wrist_bend(phi, 1.0));
  DOUBLES_EQUAL(1.0, wrist_bend(phi), 1e-9);
  CHECK(phi.allFinite());
}
