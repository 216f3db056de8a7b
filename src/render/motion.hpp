// The paper's motions as smooth pose trajectories: minimum-jerk strokes between key poses (zero
// velocity and acceleration at every reversal, as human point-to-point movements have), with key
// times and amplitudes drawn from the seed and a slight postural sway on top.
//   screw:    tightening a screw: the forearm rolls back and forth about its axis while the elbow
//             swings a little, the hand bent, so p3 reverses direction every stroke
//   depth:    the hand flexes and extends at the wrist towards and away from the cameras while
//             the forearm stays still
//   lateral:  the whole limb moves sideways back and forth (the body moves along)
//   pointing: the arm points at a sequence of targets, holding each for a moment
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "render/actor.hpp"

namespace moccd {
namespace render {

enum class MotionKind { kScrew, kDepth, kLateral, kPointing };
const char* motion_name(MotionKind kind);
bool parse_motion(const std::string& name, MotionKind* kind);

// A scalar that moves between key values along minimum-jerk strokes.
class KeyTrack {
 public:
  void add(double time, double value) { keys_.emplace_back(time, value); }
  double at(double time) const;

 private:
  std::vector<std::pair<double, double>> keys_;
};

// The sideways shift (metres, along -x) that carries the whole person out of the view and back,
// for sequences in which the limb leaves the view: 0 until 30 % of the sequence, a minimum-jerk
// stroke to distance + 0.5 m by 45 % (the hand then beyond 45 degrees off the axis, outside every
// rig preset's view), held to 60 %, back to 0 by 75 %.
double leave_view_offset(double time, double duration, double distance);

class Motion {
 public:
  // duration in seconds; the elbow is placed at depth `distance` (the sequence later shifts it so
  // that the limb's mean distance is exactly `distance`).
  Motion(MotionKind kind, HandConfiguration configuration, double distance, double duration,
         std::uint64_t seed);
  ActorPose pose(double time) const;
  MotionKind kind() const { return kind_; }

 private:
  MotionKind kind_;
  ActorPose base_;
  KeyTrack alpha1_, beta1_, roll_, flexion_, deviation_, elbow_x_, elbow_y_, elbow_z_;
  double sway_phase_[3] = {0, 0, 0};
};

}  // namespace render
}  // namespace moccd
