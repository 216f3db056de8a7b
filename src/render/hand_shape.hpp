// The hand in its own frame (origin at the wrist, x distal along the palm, y towards the thumb,
// z to the back of the hand), for each of the paper's configurations: joint angles of the fingers
// and thumb, the held object, and the point p3 of the ground truth.
#pragma once

#include "moccd/types.hpp"
#include "render/actor.hpp"

namespace moccd {
namespace render {

// A tapered cylinder with round ends from a (radius ra) to b (radius rb), hand frame.
struct Segment {
  Vec3 a, b;
  double ra = 0, rb = 0;
};

enum class HeldObject { kNone, kCup, kWrench };

struct HandShape {
  Vec3 palm_center, palm_half;
  double palm_rounding = 0;
  Vec3 thenar_center, thenar_half;  // the ball of the thumb
  Segment fingers[4][3];            // index, middle, ring, little; proximal, middle, distal
  Segment thumb[3];                 // metacarpal, proximal, distal
  HeldObject object = HeldObject::kNone;
  Vec3 object_center = Vec3::Zero();
  Vec3 tip = Vec3::Zero();          // p3 (see Actor::hand_tip)
};

// hand_length: anatomical (wrist crease to middle fingertip); girth scales the radii.
HandShape make_hand(HandConfiguration configuration, double hand_length, double girth);

}  // namespace render
}  // namespace moccd
