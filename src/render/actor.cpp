#include "render/actor.hpp"

#include <cmath>
#include <limits>

#include "render/hand_shape.hpp"
#include "render/rotations.hpp"

namespace moccd {
namespace render {
namespace {

// Fillet between the limb's blocks (elbow, wrist, finger roots): about a centimetre of skin.
constexpr double kBlend = 0.010;
// Margin of every bounding sphere: the fillet can add a little material outside a block.
constexpr double kBoundMargin = 0.006;
// Sphere tracing: a hit is closer than this; steps are shortened because some blocks (tapered
// elliptical tube, ellipsoid) give a distance slightly off a true Euclidean one.
constexpr double kHitDistance = 1e-4;
constexpr double kStepFactor = 0.8;
constexpr int kMaxSteps = 160;
constexpr int kMaxCandidates = 40;

// A world->local rotation whose local x is `axis`, with local y as close as possible to `up`.
Mat3 frame_along(const Vec3& axis, const Vec3& up) {
  const Vec3 x = axis.normalized();
  Vec3 y = up - up.dot(x) * x;
  if (y.norm() < 1e-9) y = x.unitOrthogonal();
  y.normalize();
  Mat3 to_world;
  to_world.col(0) = x;
  to_world.col(1) = y;
  to_world.col(2) = x.cross(y);
  return to_world.transpose();
}

bool ray_sphere(const Vec3& o, const Vec3& d, const Vec3& c, double r, double* t0, double* t1) {
  const Vec3 oc = o - c;
  const double b = oc.dot(d);
  const double cc = oc.squaredNorm() - r * r;
  const double disc = b * b - cc;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  *t0 = -b - s;
  *t1 = -b + s;
  return *t1 > 0;
}

}  // namespace

const char* configuration_name(HandConfiguration c) {
  switch (c) {
    case HandConfiguration::kOutstretched: return "outstretched";
    case HandConfiguration::kFist: return "fist";
    case HandConfiguration::kCup: return "cup";
    case HandConfiguration::kWrench: return "wrench";
    case HandConfiguration::kPointing: return "pointing";
  }
  return "?";
}

bool parse_configuration(const std::string& name, HandConfiguration* c) {
  for (HandConfiguration k : {HandConfiguration::kOutstretched, HandConfiguration::kFist,
                              HandConfiguration::kCup, HandConfiguration::kWrench,
                              HandConfiguration::kPointing}) {
    if (name == configuration_name(k)) {
      *c = k;
      return true;
    }
  }
  return false;
}

double Primitive::distance(const Vec3& world) const {
  const Vec3 q = to_local * (world - origin);
  switch (shape) {
    case Shape::kRoundCone: return sd_round_cone(q, length, r1, r2);
    case Shape::kTube: return sd_tube(q, tube);
    case Shape::kRoundBox: return sd_round_box(q, half, r1);
    case Shape::kEllipsoid: return sd_ellipsoid(q, half);
    case Shape::kCup: {
      // A mug about local y: closed bottom at -y, open at +y, wall r2 thick.
      const double outer = sd_cylinder_y(q, r1, half.y());
      const double inner = sd_cylinder_y(q - Vec3(0, r2 + 0.01, 0), r1 - r2, half.y());
      return std::max(outer, -inner);
    }
    case Shape::kWrenchHead: {
      // An open-end head in the local x-y plane: a flat disk with a round hole and a jaw slot
      // opening towards +y.
      // The disk's axis is local z: swap y and z for the y-axis cylinder.
      const double disk = sd_cylinder_y(Vec3(q.x(), q.z(), q.y()), r1, half.z());
      const double hole = sd_cylinder_y(Vec3(q.x(), q.z(), q.y()), r2, half.z() + 0.01);
      const double slot = sd_round_box(q - Vec3(0, r1, 0), Vec3(r2 * 0.85, r1, half.z() + 0.01), 0.0005);
      return std::max(disk, -std::min(hole, slot));
    }
  }
  return 1e9;
}

Actor::Actor(const Person& person, HandConfiguration configuration)
    : person_(person), configuration_(configuration) {
  object_material_.pattern = Material::Pattern::kSkin;  // glazed ceramic: faint mottling
  object_material_.albedo = 0.82;
  object_material_.contrast = 0.04;
  object_material_.scale = 0.03;
  object_material_.specular = 0.25;
  metal_.pattern = Material::Pattern::kKnit;  // brushed steel
  metal_.albedo = 0.50;
  metal_.contrast = 0.12;
  metal_.scale = 0.004;
  metal_.specular = 0.7;
  tip_hand_ = make_hand(configuration, person.hand_length, person.girth).tip;
}

void Actor::add(Primitive p) {
  switch (p.shape) {
    case Primitive::Shape::kRoundCone:
      p.bound_radius = 0.5 * p.length + std::max(p.r1, p.r2);
      p.bound_center = p.origin + p.to_local.transpose() * Vec3(0.5 * p.length, 0, 0);
      break;
    case Primitive::Shape::kTube: {
      const double a = p.tube.start * p.tube.length, b = p.tube.end * p.tube.length;
      const double semi = std::max(p.tube.y0, p.tube.z0) + p.tube.bulge;
      p.bound_radius = std::sqrt(0.25 * (b - a) * (b - a) + semi * semi);
      p.bound_center = p.origin + p.to_local.transpose() * Vec3(0.5 * (a + b), 0, 0);
      break;
    }
    case Primitive::Shape::kRoundBox:
    case Primitive::Shape::kEllipsoid:
      p.bound_radius = p.half.norm();
      p.bound_center = p.origin;
      break;
    case Primitive::Shape::kCup:
      p.bound_radius = std::sqrt(p.r1 * p.r1 + p.half.y() * p.half.y());
      p.bound_center = p.origin;
      break;
    case Primitive::Shape::kWrenchHead:
      p.bound_radius = std::sqrt(p.r1 * p.r1 + p.half.z() * p.half.z());
      p.bound_center = p.origin;
      break;
  }
  p.bound_radius += kBoundMargin;
  primitives_.push_back(p);
}

TubeProfile Actor::forearm_profile() const {
  TubeProfile profile;
  const double g = person_.girth;
  profile.length = person_.forearm_length;
  profile.y0 *= g;
  profile.z0 *= g;
  profile.y1 *= g;
  profile.z1 *= g;
  profile.bulge *= g;
  return profile;
}

double Actor::radius_elbow() const {
  double sy, sz;
  forearm_profile().semi_axes(0.0, &sy, &sz);
  return 0.5 * (sy + sz);
}

double Actor::radius_wrist() const {
  double sy, sz;
  forearm_profile().semi_axes(1.0, &sy, &sz);
  const HandShape hand = make_hand(configuration_, person_.hand_length, person_.girth);
  return 0.5 * (sy + hand.palm_half.y());
}

void Actor::set_pose(const ActorPose& pose) {
  primitives_.clear();
  const double g = person_.girth;
  const double fl = person_.forearm_length;
  const Mat3 R_forearm = rotation_z(pose.beta1) * rotation_y(pose.alpha1) * rotation_x(pose.roll);
  const Vec3 u = R_forearm.col(0);
  const Vec3 p1 = pose.elbow;
  const Vec3 p2 = p1 + fl * u;
  const Mat3 R_hand = R_forearm * rotation_y(pose.wrist_flexion) * rotation_z(pose.wrist_deviation);
  points_.p1 = p1;
  points_.p2 = p2;
  points_.p3 = p2 + R_hand * tip_hand_;

  // Forearm: bare skin over its whole length, the sleeve (slightly thicker cloth) over part.
  Primitive skin;
  skin.shape = Primitive::Shape::kTube;
  skin.label = kLabelForearm;
  skin.material = &person_.skin;
  skin.to_local = R_forearm.transpose();
  skin.origin = p1;
  skin.tube = forearm_profile();
  skin.tube.start = -0.02 / fl;
  skin.tube.end = 1.0 + 0.012 / fl;
  add(skin);
  const bool sleeved = person_.sleeve_end > 0.02;
  if (sleeved) {
    Primitive sleeve = skin;
    sleeve.material = &person_.sleeve;
    sleeve.blends = false;  // a cloth edge, not a fillet
    for (double* s : {&sleeve.tube.y0, &sleeve.tube.z0, &sleeve.tube.y1, &sleeve.tube.z1}) *s += 0.004;
    sleeve.tube.end = person_.sleeve_end;
    add(sleeve);
  }
  const Material* upper_material = sleeved ? &person_.sleeve : &person_.shirt;

  Primitive elbow;
  elbow.shape = Primitive::Shape::kEllipsoid;
  elbow.label = kLabelForearm;
  elbow.material = sleeved ? &person_.sleeve : &person_.skin;
  elbow.to_local = R_forearm.transpose();
  elbow.origin = p1 - 0.012 * u;
  elbow.half = Vec3(0.046, 0.046, 0.041) * g;
  add(elbow);

  // Upper arm to the shoulder, in a sleeve or a short shirt sleeve.
  const Vec3 shoulder = p1 + person_.upper_arm_length * pose.shoulder_direction.normalized();
  Primitive upper;
  upper.shape = Primitive::Shape::kRoundCone;
  upper.label = kLabelUpperArm;
  upper.material = upper_material;
  upper.to_local = frame_along(shoulder - p1, Vec3(0, 1, 0));
  upper.origin = p1;
  upper.length = (shoulder - p1).norm();
  upper.r1 = 0.046 * g;
  upper.r2 = 0.058 * g;
  add(upper);

  // Torso hanging from the shoulder, further along the shoulder direction's horizontal part.
  Vec3 lateral(pose.shoulder_direction.x(), 0, pose.shoulder_direction.z());
  lateral = lateral.norm() > 1e-6 ? lateral.normalized() : Vec3(-1, 0, 0);
  Primitive torso;
  torso.shape = Primitive::Shape::kEllipsoid;
  torso.label = kLabelTorso;
  torso.material = &person_.shirt;
  torso.blends = false;
  // Local x is vertical, so that a striped shirt has horizontal stripes.
  torso.to_local = frame_along(Vec3(0, 1, 0), lateral);
  torso.origin = shoulder + 0.15 * g * lateral + Vec3(0, 0.24, 0);
  torso.half = Vec3(0.29, 0.17, 0.11) * g;
  torso.analytic = true;
  add(torso);

  build_hand(R_hand, p2);
}

void Actor::build_hand(const Mat3& R_hand, const Vec3& wrist) {
  const HandShape hand = make_hand(configuration_, person_.hand_length, person_.girth);
  const Mat3 to_local = R_hand.transpose();
  auto at = [&](const Vec3& h) -> Vec3 { return wrist + R_hand * h; };

  Primitive palm;
  palm.shape = Primitive::Shape::kRoundBox;
  palm.label = kLabelHand;
  palm.material = &person_.skin;
  palm.to_local = to_local;
  palm.origin = at(hand.palm_center);
  palm.half = hand.palm_half;
  palm.r1 = hand.palm_rounding;
  add(palm);

  Primitive thenar = palm;
  thenar.shape = Primitive::Shape::kEllipsoid;
  thenar.origin = at(hand.thenar_center);
  thenar.half = hand.thenar_half;
  add(thenar);

  auto add_segment = [&](const Segment& s) {
    Primitive p;
    p.shape = Primitive::Shape::kRoundCone;
    p.label = kLabelHand;
    p.material = &person_.skin;
    p.origin = at(s.a);
    p.to_local = frame_along(at(s.b) - p.origin, R_hand.col(1));
    p.length = (s.b - s.a).norm();
    p.r1 = s.ra;
    p.r2 = s.rb;
    add(p);
  };
  for (const auto& finger : hand.fingers)
    for (const Segment& s : finger) add_segment(s);
  for (const Segment& s : hand.thumb) add_segment(s);

  if (hand.object == HeldObject::kCup) {
    Primitive cup;
    cup.shape = Primitive::Shape::kCup;
    cup.label = kLabelObject;
    cup.blends = false;
    cup.material = &object_material_;
    cup.to_local = to_local;
    cup.origin = at(hand.object_center);
    cup.r1 = 0.040;
    cup.r2 = 0.004;
    cup.half = Vec3(0, 0.052, 0);
    add(cup);
  } else if (hand.object == HeldObject::kWrench) {
    Primitive handle;
    handle.shape = Primitive::Shape::kRoundBox;
    handle.label = kLabelObject;
    handle.blends = false;
    handle.material = &metal_;
    handle.to_local = to_local;
    handle.origin = at(hand.object_center);
    handle.half = Vec3(0.0105, 0.092, 0.0042);
    handle.r1 = 0.0015;
    add(handle);
    Primitive head = handle;
    head.shape = Primitive::Shape::kWrenchHead;
    head.origin = at(hand.object_center + Vec3(0, 0.108, 0));
    head.r1 = 0.022;
    head.r2 = 0.0105;
    head.half = Vec3(0, 0, 0.0046);
    add(head);
  }
}

double Actor::scene_distance(const Vec3& p, const int* candidates, int count, int* nearest) const {
  double blended = 1e9, hard = 1e9, best = 1e9;
  for (int i = 0; i < count; ++i) {
    const Primitive& prim = primitives_[static_cast<std::size_t>(candidates[i])];
    // The distance to the bounding sphere is a lower bound: a block that far cannot change the
    // (smooth) minimum, so its exact distance is not needed.
    const double bound = (p - prim.bound_center).norm() - prim.bound_radius;
    if (bound > std::min(blended, hard) + kBlend && bound > best) continue;
    const double d = prim.distance(p);
    if (prim.blends) {
      blended = smooth_min(blended, d, kBlend);
    } else {
      hard = std::min(hard, d);
    }
    if (d < best) {
      best = d;
      if (nearest != nullptr) *nearest = candidates[i];
    }
  }
  return std::min(blended, hard);
}

namespace {

// Exact ray-ellipsoid intersection (the torso): nearest t > 0 or infinity, and the normal.
double ray_ellipsoid(const Primitive& e, const Vec3& o, const Vec3& d, Vec3* normal) {
  const Vec3 lo = (e.to_local * (o - e.origin)).cwiseQuotient(e.half);
  const Vec3 ld = (e.to_local * d).cwiseQuotient(e.half);
  const double a = ld.squaredNorm(), b = lo.dot(ld), c = lo.squaredNorm() - 1;
  const double disc = b * b - a * c;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = (-b - std::sqrt(disc)) / a;
  if (t <= 0) return std::numeric_limits<double>::infinity();
  const Vec3 q = lo + t * ld;  // on the unit sphere in scaled coordinates
  *normal = (e.to_local.transpose() * q.cwiseQuotient(e.half)).normalized();
  return t;
}

}  // namespace

bool Actor::trace(const Vec3& o, const Vec3& d, double t_max, ActorHit* hit) const {
  *hit = ActorHit{};
  int candidates[kMaxCandidates];
  double exits[kMaxCandidates];
  int count = 0;
  double t_start = 1e9, t_end = 0;
  double analytic_t = std::numeric_limits<double>::infinity();
  int analytic_index = -1;
  Vec3 analytic_normal = Vec3::UnitZ();
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    const Primitive& prim = primitives_[i];
    double t0, t1;
    if (!ray_sphere(o, d, prim.bound_center, prim.bound_radius, &t0, &t1)) {
      // How far (as an angle) the ray passes outside this bounding sphere: neighbouring rays
      // closer than that cannot hit it either.
      const Vec3 oc = prim.bound_center - o;
      const double along = oc.dot(d);
      if (along > 0) {
        const double gap = std::sqrt(std::max(oc.squaredNorm() - along * along, 0.0)) - prim.bound_radius;
        hit->closest = std::min(hit->closest, std::max(gap, 0.0) / along);
      }
      continue;
    }
    if (prim.analytic) {
      Vec3 n = Vec3::UnitZ();
      const double t = ray_ellipsoid(prim, o, d, &n);
      if (t < analytic_t) {
        analytic_t = t;
        analytic_index = static_cast<int>(i);
        analytic_normal = n;
      }
      continue;
    }
    if (count >= kMaxCandidates) continue;
    candidates[count] = static_cast<int>(i);
    exits[count] = t1;
    ++count;
    t_start = std::min(t_start, std::max(t0, 0.0));
    t_end = std::max(t_end, t1);
  }
  t_max = std::min(t_max, analytic_t);
  t_end = std::min(t_end, t_max);
  double t = t_start;
  for (int step = 0; count > 0 && step < kMaxSteps && t <= t_end; ++step) {
    // Blocks whose bounding sphere the ray has left cannot be hit any more.
    int live = 0;
    for (int i = 0; i < count; ++i) {
      if (exits[i] >= t) {
        candidates[live] = candidates[i];
        exits[live] = exits[i];
        ++live;
      }
    }
    count = live;
    if (count == 0) break;
    const Vec3 p = o + t * d;
    int nearest = -1;
    const double dist = scene_distance(p, candidates, count, &nearest);
    if (t > 1e-3) hit->closest = std::min(hit->closest, std::max(dist, 0.0) / t);
    if (dist < kHitDistance) {
      const double e = 2.5e-4;
      const Vec3 k0(1, -1, -1), k1(-1, -1, 1), k2(-1, 1, -1), k3(1, 1, 1);
      const Vec3 n = k0 * scene_distance(p + e * k0, candidates, count, nullptr) +
                     k1 * scene_distance(p + e * k1, candidates, count, nullptr) +
                     k2 * scene_distance(p + e * k2, candidates, count, nullptr) +
                     k3 * scene_distance(p + e * k3, candidates, count, nullptr);
      const Primitive& prim = primitives_[static_cast<std::size_t>(nearest)];
      hit->hit = true;
      hit->t = t;
      hit->normal = n.norm() > 0 ? n.normalized() : Vec3(-d);
      hit->label = prim.label;
      hit->albedo = reflectance(*prim.material, prim.to_local * (p - prim.origin), 0, 0);
      hit->specular = prim.material->specular;
      hit->closest = 0;
      return true;
    }
    t += std::max(dist * kStepFactor, 2e-5);
  }
  if (analytic_index >= 0 && analytic_t <= t_max) {
    const Primitive& prim = primitives_[static_cast<std::size_t>(analytic_index)];
    const Vec3 p = o + analytic_t * d;
    hit->hit = true;
    hit->t = analytic_t;
    hit->normal = analytic_normal;
    hit->label = prim.label;
    hit->albedo = reflectance(*prim.material, prim.to_local * (p - prim.origin), 0, 0);
    hit->specular = prim.material->specular;
    hit->closest = 0;
    return true;
  }
  return false;
}

}  // namespace render
}  // namespace moccd
