// The person in front of the cameras: a smooth, slightly elliptical, tapered forearm with a muscle
// bulge that continues into an upper arm and a torso, and a hand with palm, fingers and thumb in
// one of the paper's configurations, optionally holding a cup or a wrench. It is deliberately not
// the tracker's cone model. Geometry is a set of signed-distance primitives, rebuilt every frame
// from an ActorPose, and sphere traced.
#pragma once

#include <string>
#include <vector>

#include "moccd/types.hpp"
#include "render/sdf.hpp"
#include "render/texture.hpp"

namespace moccd {
namespace render {

enum class HandConfiguration { kOutstretched, kFist, kCup, kWrench, kPointing };
const char* configuration_name(HandConfiguration configuration);
bool parse_configuration(const std::string& name, HandConfiguration* configuration);

// Labels of the actor's parts in label masks (0 is the static scene).
enum PartLabel : int { kLabelTorso = 1, kLabelUpperArm = 2, kLabelForearm = 3, kLabelHand = 4, kLabelObject = 5 };

// One test person: dimensions and clothes.
struct Person {
  std::string name;
  double forearm_length = 0.27;   // elbow (p1) to wrist (p2), metres
  double hand_length = 0.19;      // anatomical: wrist crease to the tip of the middle finger
  double girth = 1.0;             // scale of every radius (1: an average adult)
  double upper_arm_length = 0.30;
  double sleeve_end = 0.5;        // forearm covered by the sleeve from the elbow (0 bare, 1 all)
  Material skin, sleeve, shirt;
};

// The pose of one frame. The forearm direction uses phi's convention (Rz(beta1) Ry(alpha1) x).
struct ActorPose {
  Vec3 elbow = Vec3(0, 0, 1);      // p1
  double alpha1 = 0, beta1 = 0;    // forearm direction
  double roll = 0;                 // rotation of the forearm about its axis (pronation)
  double wrist_flexion = 0;        // hand towards the palm (+) or the back of the hand (-)
  double wrist_deviation = 0;      // hand towards the thumb side (+)
  Vec3 shoulder_direction = Vec3(-0.3, -0.6, 0.7);  // from the elbow, world frame (normalised)
};

// One signed-distance building block with its pose, material and bounding sphere.
struct Primitive {
  enum class Shape { kRoundCone, kTube, kRoundBox, kEllipsoid, kCup, kWrenchHead };
  Shape shape = Shape::kRoundCone;
  int label = kLabelForearm;
  bool blends = true;          // joins the skin smoothly (false: hard union, e.g. a held object)
  bool analytic = false;       // an ellipsoid intersected exactly instead of sphere traced
  const Material* material = nullptr;
  Mat3 to_local = Mat3::Identity();  // world -> local rotation
  Vec3 origin = Vec3::Zero();        // local origin in the world
  // Shape parameters (meaning by shape): round cone (length, r1, r2); box (half, rounding);
  // ellipsoid (half); cup (radius, half height, wall); wrench head (radius, half thickness, hole).
  double length = 0, r1 = 0, r2 = 0;
  Vec3 half = Vec3::Zero();
  TubeProfile tube;
  Vec3 bound_center = Vec3::Zero();
  double bound_radius = 0;

  double distance(const Vec3& world) const;
};

struct ActorHit {
  bool hit = false;
  double t = 0;
  Vec3 normal = Vec3::UnitZ();
  double albedo = 0, specular = 0;
  int label = 0;
  double closest = 1e9;  // smallest distance / ray length seen while marching (an angle)
};

class Actor {
 public:
  Actor(const Person& person, HandConfiguration configuration);
  Actor(const Actor&) = delete;  // primitives point at this actor's materials
  Actor& operator=(const Actor&) = delete;

  // Hand length the sequence must declare for this configuration: |p3 - p2| (see hand_tip()).
  double declared_hand_length() const { return tip_hand_.norm(); }
  // p3 in the hand frame (origin at the wrist, x distal, y towards the thumb, z dorsal):
  //   outstretched: tip of the middle finger; pointing: tip of the index finger;
  //   fist, cup, wrench: the distal end of the fist, on the back of the middle finger's proximal
  //   phalanx halfway between its knuckle (MCP) and its middle joint (PIP).
  const Vec3& hand_tip() const { return tip_hand_; }

  // Rebuilds every primitive for a pose.
  void set_pose(const ActorPose& pose);
  LimbPoints points() const { return points_; }
  // Nominal radii for phi (the tracker's cones cannot match this actor exactly): r1 is the mean
  // semi-axis of the forearm at the elbow, r4 the mean of the wrist's and the palm's half widths.
  double radius_elbow() const;
  double radius_wrist() const;

  // Sphere traces a unit ray up to t_max.
  bool trace(const Vec3& origin, const Vec3& dir, double t_max, ActorHit* hit) const;

  // Bounding spheres of every primitive, for the screen-space box of the actor.
  const std::vector<Primitive>& primitives() const { return primitives_; }

 private:
  TubeProfile forearm_profile() const;
  void build_hand(const Mat3& R_hand, const Vec3& wrist);
  double scene_distance(const Vec3& p, const int* candidates, int count, int* nearest) const;
  void add(Primitive primitive);

  Person person_;
  HandConfiguration configuration_;
  Material object_material_, metal_;
  Vec3 tip_hand_ = Vec3::Zero();
  LimbPoints points_;
  std::vector<Primitive> primitives_;
};

}  // namespace render
}  // namespace moccd
