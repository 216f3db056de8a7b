#include "render/motion.hpp"

#include <cmath>

#include "moccd/angles.hpp"
#include "render/random.hpp"

namespace moccd {
namespace render {
namespace {

double minimum_jerk(double s) { return s * s * s * (10 - 15 * s + 6 * s * s); }

}  // namespace

const char* motion_name(MotionKind kind) {
  switch (kind) {
    case MotionKind::kScrew: return "screw";
    case MotionKind::kDepth: return "depth";
    case MotionKind::kLateral: return "lateral";
    case MotionKind::kPointing: return "pointing";
  }
  return "?";
}

bool parse_motion(const std::string& name, MotionKind* kind) {
  for (MotionKind k : {MotionKind::kScrew, MotionKind::kDepth, MotionKind::kLateral, MotionKind::kPointing}) {
    if (name == motion_name(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

double KeyTrack::at(double time) const {
  if (keys_.empty()) return 0;
  if (time <= keys_.front().first) return keys_.front().second;
  for (std::size_t i = 1; i < keys_.size(); ++i) {
    if (time <= keys_[i].first) {
      const double span = keys_[i].first - keys_[i - 1].first;
      const double s = span > 0 ? (time - keys_[i - 1].first) / span : 1;
      return keys_[i - 1].second + (keys_[i].second - keys_[i - 1].second) * minimum_jerk(s);
    }
  }
  return keys_.back().second;
}

double leave_view_offset(double time, double duration, double distance) {
  const double away = -(distance + 0.5);
  KeyTrack track;
  track.add(0.30 * duration, 0);
  track.add(0.45 * duration, away);
  track.add(0.60 * duration, away);
  track.add(0.75 * duration, 0);
  return track.at(time);
}

Motion::Motion(MotionKind kind, HandConfiguration configuration, double distance, double duration,
               std::uint64_t seed)
    : kind_(kind) {
  Random r(hash_key(seed, 0x30710));
  // A person at the left of the view reaching to the right: elbow left of the centre, upper arm
  // going up, left and away to the shoulder.
  const double elbow_dy = 0.03 * r.normal();  // y before x: random.hpp says why
  const double elbow_dx = 0.04 * r.normal();
  base_.elbow = Vec3(-0.20 + elbow_dx, 0.06 + elbow_dy, distance);
  base_.alpha1 = 0.10 * r.normal();
  base_.beta1 = 0.08 * r.normal();
  // The back of the hand towards the cameras, thumb up; a cup is held with the back of the hand
  // tilted up, so that the cup shows below the hand instead of hiding behind it.
  base_.roll = configuration == HandConfiguration::kCup ? kPi - 0.9 : kPi;
  base_.shoulder_direction = Vec3(-0.45 + 0.1 * r.normal(), -0.55, 0.70).normalized();
  for (double& phase : sway_phase_) phase = r.uniform(0, 2 * kPi);

  const double x = base_.elbow.x(), y = base_.elbow.y(), z = base_.elbow.z();
  const double end = duration + 1.0;
  auto constant = [&](KeyTrack& track, double value) { track.add(0, value); };
  switch (kind) {
    case MotionKind::kScrew: {
      // Strokes of 0.7-1.1 s with short pauses at each reversal.
      const double amplitude = r.uniform(0.55, 0.75);
      const double swing = r.uniform(0.08, 0.14);
      double t = 0;
      int side = 1;
      while (t < end) {
        roll_.add(t, base_.roll + side * amplitude * r.uniform(0.85, 1.0));
        beta1_.add(t, base_.beta1 + side * swing * r.uniform(0.8, 1.0));
        t += r.uniform(0.10, 0.25);  // pause at the reversal
        roll_.add(t, base_.roll + side * amplitude * r.uniform(0.85, 1.0));
        beta1_.add(t, base_.beta1 + side * swing * r.uniform(0.8, 1.0));
        t += r.uniform(0.7, 1.1);
        side = -side;
      }
      constant(alpha1_, base_.alpha1);
      constant(flexion_, 0.15);
      constant(deviation_, 0.30);
      constant(elbow_x_, x);
      constant(elbow_y_, y);
      constant(elbow_z_, z);
      break;
    }
    case MotionKind::kDepth: {
      double t = 0;
      int side = 1;
      while (t < end) {
        flexion_.add(t, side > 0 ? r.uniform(0.55, 0.85) : -r.uniform(0.45, 0.75));
        t += r.uniform(0.15, 0.4);
        flexion_.add(t, side > 0 ? r.uniform(0.55, 0.85) : -r.uniform(0.45, 0.75));
        t += r.uniform(0.9, 1.4);
        side = -side;
      }
      constant(alpha1_, base_.alpha1);
      constant(beta1_, base_.beta1);
      constant(roll_, base_.roll + 0.1 * r.normal());
      constant(deviation_, 0.05);
      constant(elbow_x_, x);
      constant(elbow_y_, y);
      constant(elbow_z_, z);
      break;
    }
    case MotionKind::kLateral: {
      const double amplitude = r.uniform(0.14, 0.20);
      double t = 0;
      int side = 1;
      while (t < end) {
        elbow_x_.add(t, x + side * amplitude);
        elbow_y_.add(t, y + 0.03 * r.normal());
        elbow_z_.add(t, z + 0.03 * r.normal());
        t += r.uniform(0.2, 0.5);
        elbow_x_.add(t, x + side * amplitude);
        elbow_y_.add(t, y + 0.03 * r.normal());
        elbow_z_.add(t, z + 0.03 * r.normal());
        t += r.uniform(1.4, 2.0);
        side = -side;
      }
      constant(alpha1_, base_.alpha1);
      constant(beta1_, base_.beta1);
      constant(roll_, base_.roll - 0.6);
      constant(flexion_, 0.1);
      constant(deviation_, 0.1);
      break;
    }
    case MotionKind::kPointing: {
      double t = 0;
      while (t < end) {
        // A target: forearm direction and a small elbow shift that goes with it.
        const double a = r.uniform(-0.45, 0.35), b = r.uniform(-0.35, 0.30);
        for (int k = 0; k < 2; ++k) {
          alpha1_.add(t, a);
          beta1_.add(t, b);
          elbow_x_.add(t, x + 0.10 * b);
          elbow_y_.add(t, y + 0.12 * b);
          elbow_z_.add(t, z - 0.10 * a);
          flexion_.add(t, -0.1 + 0.1 * a);
          t += k == 0 ? r.uniform(0.4, 0.8) : r.uniform(0.7, 1.1);  // hold, then move
        }
      }
      constant(roll_, base_.roll - 0.2);
      constant(deviation_, 0.0);
      break;
    }
  }
}

ActorPose Motion::pose(double t) const {
  ActorPose p = base_;
  p.alpha1 = alpha1_.at(t);
  p.beta1 = beta1_.at(t);
  p.roll = roll_.at(t);
  p.wrist_flexion = flexion_.at(t);
  p.wrist_deviation = deviation_.at(t);
  // Postural sway: a few millimetres at 0.2-0.5 Hz.
  const Vec3 sway(0.004 * std::sin(2 * kPi * 0.31 * t + sway_phase_[0]),
                  0.003 * std::sin(2 * kPi * 0.23 * t + sway_phase_[1]),
                  0.005 * std::sin(2 * kPi * 0.17 * t + sway_phase_[2]));
  p.elbow = Vec3(elbow_x_.at(t), elbow_y_.at(t), elbow_z_.at(t)) + sway;
  return p;
}

}  // namespace render
}  // namespace moccd
