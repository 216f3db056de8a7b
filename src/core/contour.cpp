#include "moccd/contour.hpp"

#include <algorithm>
#include <cmath>

#include "moccd/akima.hpp"
#include "moccd/dual.hpp"

namespace moccd {

namespace {

using D = Dual<kPhiDim>;
constexpr int kPoints = capacity::kOutlinePoints;

// Twice the signed area of the control polygon, closed from the last point back to the first
// (across the elbow). Positive: the interior is on the left of the direction of travel.
Real twice_signed_area(const Vec2 points[kPoints]) {
  Real sum = 0;
  for (int i = 0; i < kPoints; ++i) {
    const Vec2& a = points[i];
    const Vec2& b = points[(i + 1) % kPoints];
    sum += a(0) * b(1) - b(0) * a(1);
  }
  return sum;
}

}  // namespace

Status LimbContour::configure(const PersonDimensions& person, int samples_per_camera, Message& error) {
  return configure(person, samples_per_camera, HandOutline::kPaper, error);
}

Status LimbContour::configure(const PersonDimensions& person, int samples_per_camera, HandOutline outline,
                              Message& error) {
  if (!(std::isfinite(person.forearm_length) && person.forearm_length > 0 && std::isfinite(person.hand_length) &&
        person.hand_length > 0)) {
    error.set("forearm and hand lengths must be positive and finite (%g, %g m)", person.forearm_length,
              person.hand_length);
    return Status::kInvalidArgument;
  }
  if (samples_per_camera < kMinSamples || samples_per_camera > capacity::kMaxSamplePoints) {
    error.set("samples per camera %d outside %d..%d", samples_per_camera, kMinSamples, capacity::kMaxSamplePoints);
    return Status::kInvalidArgument;
  }
  person_ = person;
  outline_ = outline;
  samples_ = samples_per_camera;
  return Status::kOk;
}

Status LimbContour::outline_3d(const Phi& phi, const Vec3& camera_center_world, Vec3 out[kPoints]) const {
  return limb_outline(phi, person_, camera_center_world, out, outline_);
}

Status LimbContour::compute(const Phi& phi, const Camera& camera, CameraContour& out) const {
  out.sample_count = 0;
  out.length_px = 0;
  if (samples_ < kMinSamples) return out.status = Status::kInvalidArgument;  // not configured
  if (!phi.allFinite() || !camera.initialised()) return out.status = Status::kInvalidArgument;

  PhiT<D> seeded;
  for (int i = 0; i < kPhiDim; ++i) seeded(i) = D::variable(phi(i), i);
  Vec3T<D> outline[kPoints];
  const Status outline_status = limb_outline(seeded, person_, camera.center_world(), outline, outline_);
  if (!ok(outline_status)) return out.status = outline_status;

  // Project the control points; the duals carry d pixel / d phi through the camera model.
  D px[kPoints], py[kPoints];
  for (int i = 0; i < kPoints; ++i) {
    Eigen::Matrix<D, 2, 1> pixel;
    const Projection projection = camera.project_generic(outline[i], &pixel);
    if (projection == Projection::kBehindCamera) return out.status = Status::kDegenerate;
    if (projection == Projection::kOutsideValidRadius) return out.status = Status::kMissing;
    px[i] = pixel(0);
    py[i] = pixel(1);
    out.control_points[i] = Vec2(pixel(0).v, pixel(1).v);
  }

  // Cumulative chord length: the curve parameter.
  D s[kPoints];
  s[0] = 0.0;
  for (int i = 1; i < kPoints; ++i) {
    const D dx = px[i] - px[i - 1];
    const D dy = py[i] - py[i - 1];
    const Real chord2 = dx.v * dx.v + dy.v * dy.v;
    if (!(chord2 >= contour_limits::kMinChordPx * contour_limits::kMinChordPx)) {
      return out.status = Status::kDegenerate;
    }
    s[i] = s[i - 1] + sqrt(dx * dx + dy * dy);
  }
  const Real area2 = twice_signed_area(out.control_points);
  if (!(std::abs(area2) >= 2 * contour_limits::kMinAreaPx2)) return out.status = Status::kDegenerate;
  // Interior on the left (positive area): the outward normal is the tangent turned clockwise in
  // these coordinates, (t_y, -t_x); otherwise the opposite.
  const Real outward = area2 > 0 ? 1.0 : -1.0;

  Akima<D> curve_x, curve_y;
  if (!curve_x.init(s, px, kPoints) || !curve_y.init(s, py, kPoints)) return out.status = Status::kDegenerate;

  const D& total = s[kPoints - 1];
  out.length_px = total.v;
  bool any_valid = false;
  for (int k = 0; k < samples_; ++k) {
    ContourSample& sample = out.samples[k];
    // Fixed relative position: s_k / S does not depend on phi.
    const D s_k = total * (static_cast<Real>(k) / (samples_ - 1));
    Real tx, ty;
    const int interval = curve_x.interval(s_k.v);  // curve_y's too: both have the knots s
    const D x = curve_x.eval_with_slope_in(interval, s_k, &tx);
    const D y = curve_y.eval_with_slope_in(interval, s_k, &ty);
    sample.point = Vec2(x.v, y.v);
    sample.jacobian.row(0) = x.d.transpose();
    sample.jacobian.row(1) = y.d.transpose();
    sample.arc_length = s_k.v;
    {
      // Width across the limb: between the two outline points of each cross-section, i and
      // kPoints - 1 - i, linear along the curve between control points.
      const int i = std::min(interval, kPoints - 2);
      const auto width_at = [&](int c) {
        return (out.control_points[c] - out.control_points[kPoints - 1 - c]).norm();
      };
      const Real t = std::clamp((s_k.v - s[i].v) / (s[i + 1].v - s[i].v), Real(0), Real(1));
      sample.width_px = (1 - t) * width_at(i) + t * width_at(i + 1);
    }
    Vec2 tangent(tx, ty);
    if (!(tangent.norm() > 1e-9)) {
      // A stationary point of the cubic (possible only at a cusp of the control polygon): the
      // direction of the chord of its interval stands in for the tangent.
      tangent = out.control_points[interval + 1] - out.control_points[interval];
    }
    tangent.normalize();
    sample.normal = outward * Vec2(tangent(1), -tangent(0));
    sample.valid = camera.in_image(sample.point);
    any_valid = any_valid || sample.valid;
  }
  out.sample_count = samples_;
  return out.status = any_valid ? Status::kOk : Status::kMissing;
}

}  // namespace moccd
