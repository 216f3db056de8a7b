#include "render/hand_shape.hpp"

#include <cmath>

namespace moccd {
namespace render {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Anatomical proportions as fractions of the hand length (wrist crease to middle fingertip).
struct FingerLayout {
  double mcp_x, mcp_y;  // knuckle position
  double length;        // knuckle to fingertip, straight
  double splay;         // spread about z, degrees
  double radius;        // proximal radius as a multiple of the middle finger's
};
const FingerLayout kFingers[4] = {
    {0.520, 0.105, 0.420, 4.0, 0.98},   // index
    {0.535, 0.000, 0.465, 0.0, 1.00},   // middle
    {0.515, -0.100, 0.430, -4.0, 0.95},  // ring
    {0.470, -0.190, 0.340, -9.0, 0.84},  // little
};
// Share of a finger's length in its proximal, middle and distal phalanx.
const double kPhalanx[3] = {0.46, 0.30, 0.24};

struct Flexion {
  double mcp, pip, dip;  // degrees, towards the palm
};

Flexion finger_flexion(HandConfiguration c, int finger) {
  switch (c) {
    case HandConfiguration::kOutstretched: return {6, 6, 4};
    case HandConfiguration::kFist: return {88, 100, 65};
    case HandConfiguration::kPointing: return finger == 0 ? Flexion{4, 4, 2} : Flexion{88, 100, 65};
    case HandConfiguration::kCup: return {40, 55, 35};
    case HandConfiguration::kWrench: return {80, 95, 60};
  }
  return {0, 0, 0};
}

// Direction in the hand frame after flexing by `flex` degrees and spreading by `splay` degrees.
Vec3 finger_direction(double flex, double splay) {
  const double f = flex * kDeg, s = splay * kDeg;
  return Vec3(std::cos(f) * std::cos(s), std::cos(f) * std::sin(s), -std::sin(f));
}

// Dorsal normal of a phalanx flexed by `flex` degrees.
Vec3 dorsal_normal(double flex) { return Vec3(std::sin(flex * kDeg), 0, std::cos(flex * kDeg)); }

}  // namespace

HandShape make_hand(HandConfiguration configuration, double L, double girth) {
  HandShape h;
  const double r_middle = 0.0098 * girth;
  // Palm: from the wrist to the knuckles, slightly towards the little finger side.
  h.palm_center = Vec3(0.27 * L, -0.03 * L, 0.0);
  h.palm_half = Vec3(0.25 * L, 0.215 * L, 0.0145 * girth);
  h.palm_rounding = 0.012 * girth;
  h.thenar_center = Vec3(0.17 * L, 0.12 * L, -0.006 * girth);
  h.thenar_half = Vec3(0.13 * L, 0.07 * L, 0.017 * girth);

  const bool spread = configuration == HandConfiguration::kOutstretched;
  for (int f = 0; f < 4; ++f) {
    const FingerLayout& k = kFingers[f];
    const Flexion flex = finger_flexion(configuration, f);
    const double splay = spread ? 1.5 * k.splay : 0.3 * k.splay;
    const double r0 = r_middle * k.radius;
    const double radii[4] = {r0, 0.9 * r0, 0.82 * r0, 0.74 * r0};
    const double angles[3] = {flex.mcp, flex.mcp + flex.pip, flex.mcp + flex.pip + flex.dip};
    Vec3 joint(k.mcp_x * L, k.mcp_y * L, 0.0);
    for (int p = 0; p < 3; ++p) {
      double len = kPhalanx[p] * k.length * L;
      if (p == 2) len -= radii[3];  // the fingertip's round end completes the length
      const Vec3 next = joint + len * finger_direction(angles[p], splay);
      h.fingers[f][p] = Segment{joint, next, radii[p], radii[p + 1]};
      joint = next;
    }
  }

  // Thumb directions (metacarpal, proximal, distal) per configuration.
  Vec3 d[3];
  switch (configuration) {
    case HandConfiguration::kOutstretched:
      d[0] = Vec3(0.70, 0.60, -0.30); d[1] = Vec3(0.80, 0.50, -0.20); d[2] = Vec3(0.88, 0.40, -0.15);
      break;
    case HandConfiguration::kCup:
      d[0] = Vec3(0.75, 0.45, -0.50); d[1] = Vec3(0.70, 0.10, -0.70); d[2] = Vec3(0.60, -0.20, -0.75);
      break;
    default:  // fist, pointing, wrench: the thumb lies across the middle phalanges
      d[0] = Vec3(0.80, 0.35, -0.50); d[1] = Vec3(0.45, -0.55, -0.70); d[2] = Vec3(0.20, -0.85, -0.50);
      break;
  }
  const double thumb_len[3] = {0.23 * L, 0.16 * L, 0.12 * L};
  const double thumb_r[4] = {0.0125 * girth, 0.0112 * girth, 0.0100 * girth, 0.0088 * girth};
  Vec3 joint(0.10 * L, 0.11 * L, -0.012 * girth);
  for (int p = 0; p < 3; ++p) {
    const Vec3 next = joint + thumb_len[p] * d[p].normalized();
    h.thumb[p] = Segment{joint, next, thumb_r[p], thumb_r[p + 1]};
    joint = next;
  }

  switch (configuration) {
    case HandConfiguration::kCup:
      h.object = HeldObject::kCup;
      h.object_center = Vec3(0.44 * L, -0.02 * L, -0.062);
      break;
    case HandConfiguration::kWrench:
      h.object = HeldObject::kWrench;
      h.object_center = Vec3(0.47 * L, 0.055, -0.036 * girth);
      break;
    default: break;
  }

  // p3.
  const Segment& middle_proximal = h.fingers[1][0];
  switch (configuration) {
    case HandConfiguration::kOutstretched: {
      const Segment& tip = h.fingers[1][2];
      h.tip = tip.b + tip.rb * (tip.b - tip.a).normalized();
      break;
    }
    case HandConfiguration::kPointing: {
      const Segment& tip = h.fingers[0][2];
      h.tip = tip.b + tip.rb * (tip.b - tip.a).normalized();
      break;
    }
    default: {
      const double flex = finger_flexion(configuration, 1).mcp;
      h.tip = 0.5 * (middle_proximal.a + middle_proximal.b) +
              0.5 * (middle_proximal.ra + middle_proximal.rb) * dorsal_normal(flex);
      break;
    }
  }
  return h;
}

}  // namespace render
}  // namespace moccd
