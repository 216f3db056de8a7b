// The hand-forearm model of the paper, section 4.1: a kinematic chain of forearm (elbow p1 to
// wrist p2) and hand (p2 to fingertip p3), covered by five truncated cones and one complete cone
// whose radii follow from r1 and r4 (Eq. 7). The functions are templates on the scalar so that the
// contour code can run them on dual numbers and get exact Jacobians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cmath>
#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/dual.hpp"
#include "moccd/status.hpp"
#include "moccd/types.hpp"

namespace moccd {

// Which outline the hand has (limb_model::sections_of). The paper's is a flat hand, fingers
// together; a deployment whose task is pointing may choose the pointing hand.
enum class HandOutline : std::uint8_t { kPaper, kPointing };
const char* hand_outline_name(HandOutline outline);

struct PersonDimensions {
  Real forearm_length;  // metres, elbow p1 to wrist p2
  Real hand_length;     // metres, wrist p2 to fingertip p3
};

namespace limb_model {

// Eq. 7 of the paper.
inline constexpr Real kR2PerR1 = 0.8;
inline constexpr Real kR3PerR1 = 0.65;
inline constexpr Real kR5PerR4 = 1.1;
inline constexpr Real kR6 = 0.026;  // metres, constant

enum class Segment { kForearm, kHand };
enum class RadiusRule { kTimesR1, kTimesR4, kMetres };

// One cross-section of the model: where it sits on the axis and how its radius follows from phi.
struct Section {
  Segment segment;  // whose axis it sits on
  Real fraction;    // position along that segment: 0 at its start (p1 or p2), 1 at its end
  RadiusRule rule;
  Real factor;      // radius = factor * r1, factor * r4, or factor metres
};

// THE table of the model's cross-sections, from the elbow to the fingertip. The paper's Fig. 3
// fixes the axial positions but is not in its text; these come from hand and forearm anatomy
// (adult anthropometric proportions):
// - r1 at the elbow p1: the forearm is widest just below the elbow, over the muscle bellies of the
//   flexors and of brachioradialis.
// - r2 = 0.8 r1 at mid-forearm: the muscles turn into tendons over the distal half, so the girth
//   falls steadily from the proximal third towards the wrist.
// - r3 = 0.65 r1 at 0.9 of the forearm: the narrowest part lies a few centimetres proximal of the
//   wrist joint, before the radius and ulna flare out to their styloid processes. Keeping it off
//   the wrist also keeps its outline points distinct from r4's whatever r1 and r4 are.
// - r4 at the wrist p2, where the hand (flat, so its "radius" is half its breadth) begins.
// - r5 = 1.1 r4 at 0.55 of the hand: the knuckles (metacarpophalangeal joints). The palm, wrist
//   crease to knuckles, is about 0.55 to 0.6 of the hand length (wrist crease to middle
//   fingertip), and hand breadth is greatest across the metacarpal heads.
// - r6 = 0.026 m at 0.8 of the hand: the fingers held together, around the proximal
//   interphalangeal joints.
// - radius 0 at the fingertip p3: the complete cone's apex.
inline constexpr Section kSections[capacity::kSections] = {
    {Segment::kForearm, 0.0, RadiusRule::kTimesR1, 1.0},
    {Segment::kForearm, 0.5, RadiusRule::kTimesR1, kR2PerR1},
    {Segment::kForearm, 0.9, RadiusRule::kTimesR1, kR3PerR1},
    {Segment::kHand, 0.0, RadiusRule::kTimesR4, 1.0},
    {Segment::kHand, 0.55, RadiusRule::kTimesR4, kR5PerR4},
    {Segment::kHand, 0.8, RadiusRule::kMetres, kR6},
    {Segment::kHand, 1.0, RadiusRule::kMetres, 0.0},
};
// A pointing hand's outline: the forearm, the wrist and the knuckles as above, then one finger.
// The paper's outline is a flat hand with the fingers together; on a pointing hand its breadth
// past the knuckles lies over background on both sides of the index finger, and the fit pulls its
// tip back onto the palm by tilting the hand (docs/moccd.md). Here the folded fingers end a little
// past the knuckles, and the section at 0.65 of the hand is the index finger alone: about 1.8 cm
// across (adult index finger breadth at the proximal phalanx), so 0.9 cm; its cone runs to the
// fingertip p3. Measured on the rendered ranking suite, pointing hands: pairs under 12 cm 35 -> 39
// of 48, frames valid while more than 12 cm off 173 -> 176 (29 -> 39 and 221 -> 111 with the wider
// prior of before ec4b4ee); flat outstretched hands get worse (41 -> 40, 70 -> 117), so it is an
// outline for a task known to point, not a default.
inline constexpr Real kPointingFingerRadius = 0.009;  // metres
inline constexpr Real kPointingFingerAt = 0.65;       // of the hand length
// The paper's r6 section, the one the finger replaces: the last before the fingertip.
inline constexpr int kFingerSection = capacity::kSections - 2;
static_assert(kSections[kFingerSection].rule == RadiusRule::kMetres && kSections[kFingerSection].factor == kR6,
              "the finger replaces r6");

// The paper's table with the finger in place of r6, so that the sections they share stay one.
struct SectionTable {
  Section sections[capacity::kSections];
};
constexpr SectionTable pointing_sections() {
  SectionTable table{};
  for (int i = 0; i < capacity::kSections; ++i) table.sections[i] = kSections[i];
  table.sections[kFingerSection] = {Segment::kHand, kPointingFingerAt, RadiusRule::kMetres, kPointingFingerRadius};
  return table;
}
inline constexpr SectionTable kPointingSections = pointing_sections();

// The cross-sections of an outline.
constexpr const Section* sections_of(HandOutline outline) {
  return outline == HandOutline::kPointing ? kPointingSections.sections : kSections;
}

// Sections with a radius (all but the fingertip): each gives one outline point on either side.
inline constexpr int kRadiusSections = capacity::kSections - 1;
static_assert(2 * kRadiusSections + 1 == capacity::kOutlinePoints, "13 outline points: 6 per side + tip");

// Below this sine of the angle between the camera-to-wrist vector and a segment's axis, the segment
// points at the camera: its outline direction is undefined (and its derivatives unbounded).
inline constexpr Real kMinViewSine = 1e-3;

}  // namespace limb_model

template <typename T>
using Vec3T = Eigen::Matrix<T, 3, 1>;
template <typename T>
using PhiT = Eigen::Matrix<T, kPhiDim, 1>;

// p1, p2, p3 and the unit axes of forearm and hand, on any scalar.
template <typename T>
struct LimbGeometry {
  Vec3T<T> p1, p2, p3;
  Vec3T<T> forearm_axis;  // unit, p1 -> p2
  Vec3T<T> hand_axis;     // unit, p2 -> p3
};

// Rz(beta) Ry(alpha) [1, 0, 0]^T, right-handed rotations about the world axes.
template <typename T>
Vec3T<T> limb_direction(const T& alpha, const T& beta) {
  using std::cos;
  using std::sin;
  const T ca = cos(alpha);
  return Vec3T<T>(cos(beta) * ca, sin(beta) * ca, -sin(alpha));
}

// Eq. 5 and 6 with dataset-format.md's convention (alpha2, beta2 absolute in the world frame).
template <typename T>
LimbGeometry<T> limb_geometry(const PhiT<T>& phi, const PersonDimensions& person) {
  LimbGeometry<T> g;
  g.p1 = Vec3T<T>(phi(kP1x), phi(kP1y), phi(kP1z));
  g.forearm_axis = limb_direction(phi(kAlpha1), phi(kBeta1));
  g.hand_axis = limb_direction(phi(kAlpha2), phi(kBeta2));
  g.p2 = g.p1 + g.forearm_axis * T(person.forearm_length);
  g.p3 = g.p2 + g.hand_axis * T(person.hand_length);
  return g;
}

// Radius of every section of the outline (the last, the fingertip, is 0).
template <typename T>
void section_radii(const PhiT<T>& phi, T radii[capacity::kSections], HandOutline outline = HandOutline::kPaper) {
  using limb_model::RadiusRule;
  const limb_model::Section* sections = limb_model::sections_of(outline);
  for (int i = 0; i < capacity::kSections; ++i) {
    const limb_model::Section& s = sections[i];
    switch (s.rule) {
      case RadiusRule::kTimesR1: radii[i] = s.factor * phi(kR1); break;
      case RadiusRule::kTimesR4: radii[i] = s.factor * phi(kR4); break;
      case RadiusRule::kMetres: radii[i] = T(s.factor); break;
    }
  }
}

// The 13 outline points of the model (with the hand's `outline`) as camera `camera_center` sees
// it; on any scalar.
//
// The paper cuts the model with the plane spanned by the camera-to-wrist vector v and the forearm
// direction. Taken literally that plane contains the camera centre, so all of it projects onto a
// single image line (the projected axis) and offsets within it have no width in the image. What
// gives the silhouette is the offset along that plane's normal: e = v x axis / |v x axis|,
// perpendicular to both the line of sight and the axis (the silhouette direction of a cylinder
// seen from afar; tests/geometry/test_silhouette.cpp measures how close this comes). So each section contributes
// centre +/- r e, the cut of the model by the plane through the axis perpendicular to the paper's.
//
// One line of sight, v = p2 - camera_center, serves every section, as in the paper. Forearm
// sections use the forearm axis, hand sections the hand axis. At the wrist the forearm ends at
// the r3 section and the hand starts at the r4 section at p2; when the hand bends, the piece
// between them joins the two outlines (a short truncated cone between different axes) and the
// outline stays continuous. Side A is +e, side B is -e. Order: side A from the elbow to the
// fingers, the fingertip, side B back to the elbow.
//
// kDegenerate when a segment points at the camera (sine below limb_model::kMinViewSine), when the
// camera sits at the wrist, or when r1 or r4 is not positive.
template <typename T>
Status limb_outline(const PhiT<T>& phi, const PersonDimensions& person, const Vec3& camera_center,
                    Vec3T<T> out[capacity::kOutlinePoints], HandOutline outline = HandOutline::kPaper) {
  using std::sqrt;
  using limb_model::kRadiusSections;
  if (!(value_of(phi(kR1)) > 0) || !(value_of(phi(kR4)) > 0)) return Status::kDegenerate;
  const LimbGeometry<T> g = limb_geometry(phi, person);
  const Vec3T<T> view = g.p2 - camera_center.cast<T>();
  const Real view_length = std::sqrt(value_of(view.squaredNorm()));
  if (!(view_length > 0)) return Status::kDegenerate;
  Vec3T<T> side[2];  // outline direction of the forearm, then the hand
  const Vec3T<T>* axes[2] = {&g.forearm_axis, &g.hand_axis};
  for (int k = 0; k < 2; ++k) {
    const Vec3T<T> n = view.cross(*axes[k]);
    const T length = sqrt(n.squaredNorm());
    // The axes are unit vectors, so |v x axis| / |v| is the sine of the angle between them.
    if (!(value_of(length) > limb_model::kMinViewSine * view_length)) return Status::kDegenerate;
    side[k] = n / length;
  }
  T radii[capacity::kSections];
  section_radii(phi, radii, outline);
  const limb_model::Section* sections = limb_model::sections_of(outline);
  for (int i = 0; i < capacity::kSections; ++i) {
    const limb_model::Section& s = sections[i];
    const bool hand = s.segment == limb_model::Segment::kHand;
    const Vec3T<T>& start = hand ? g.p2 : g.p1;
    const Vec3T<T>& axis = hand ? g.hand_axis : g.forearm_axis;
    const Real length = hand ? person.hand_length : person.forearm_length;
    const Vec3T<T> centre = start + axis * T(s.fraction * length);
    if (i == kRadiusSections) {
      out[kRadiusSections] = centre;  // the fingertip
      continue;
    }
    const Vec3T<T> offset = side[hand ? 1 : 0] * radii[i];
    out[i] = centre + offset;
    out[capacity::kOutlinePoints - 1 - i] = centre - offset;
  }
  return Status::kOk;
}

// The angle between the forearm and hand axes of phi (radians, 0 = a straight wrist).
Real wrist_bend(const Phi& phi);

// Turns the hand axis of phi towards the forearm axis, in the plane of the two, until the wrist
// bends by at most max_bend; leaves phi as it is when it bends less. Returns whether it changed phi.
bool limit_wrist_bend(Phi& phi, Real max_bend);

// p1, p2, p3 of phi (Eq. 5 and 6).
LimbPoints limb_points(const Phi& phi, const PersonDimensions& person);
// The same, with the Jacobians d p2 / d phi and d p3 / d phi (3x9); either may be null.
LimbPoints limb_points(const Phi& phi, const PersonDimensions& person, Mat3x9* dp2_dphi, Mat3x9* dp3_dphi);

}  // namespace moccd
