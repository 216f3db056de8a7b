#include "moccd/reference/curve_points.hpp"

#include <cmath>

#include "moccd/akima.hpp"
#include "moccd/contour.hpp"

namespace moccd {
namespace reference {

Status curve_points(const Phi& phi, const PersonDimensions& person, const Camera& camera,
                    int samples, CurvePoints& out) {
  constexpr int kPoints = capacity::kOutlinePoints;
  out.count = 0;
  if (samples < 2 || samples > capacity::kMaxSamplePoints || !phi.allFinite()) {
    return Status::kInvalidArgument;
  }
  Vec3 outline[kPoints];
  const Status outline_status = limb_outline(phi, person, camera.center_world(), outline);
  if (!ok(outline_status)) return outline_status;
  Real px[kPoints], py[kPoints], s[kPoints];
  for (int i = 0; i < kPoints; ++i) {
    Vec2 pixel;
    const Projection projection = camera.project_generic(outline[i], &pixel);
    if (projection == Projection::kBehindCamera) return Status::kDegenerate;
    if (projection == Projection::kOutsideValidRadius) return Status::kMissing;
    px[i] = pixel(0);
    py[i] = pixel(1);
  }
  s[0] = 0;
  Real area2 = 0;  // twice the signed area of the control polygon closed across the elbow
  for (int i = 0; i < kPoints; ++i) {
    const int j = (i + 1) % kPoints;
    area2 += px[i] * py[j] - px[j] * py[i];
    if (i == 0) continue;
    const Real dx = px[i] - px[i - 1];
    const Real dy = py[i] - py[i - 1];
    const Real chord2 = dx * dx + dy * dy;
    if (!(chord2 >= contour_limits::kMinChordPx * contour_limits::kMinChordPx)) return Status::kDegenerate;
    s[i] = s[i - 1] + std::sqrt(chord2);
  }
  if (!(std::abs(area2) >= 2 * contour_limits::kMinAreaPx2)) return Status::kDegenerate;
  const Real outward = area2 > 0 ? 1.0 : -1.0;
  Akima<Real> curve_x, curve_y;
  if (!curve_x.init(s, px, kPoints) || !curve_y.init(s, py, kPoints)) return Status::kDegenerate;
  const Real total = s[kPoints - 1];
  for (int k = 0; k < samples; ++k) {
    const Real s_k = total * (static_cast<Real>(k) / (samples - 1));
    Real tx, ty;
    out.point[k] = Vec2(curve_x.eval(s_k, &tx), curve_y.eval(s_k, &ty));
    Vec2 tangent(tx, ty);
    if (!(tangent.norm() > 1e-9)) {
      // As LimbContour: at a stationary point of the cubic the chord stands in for the tangent.
      const int i = curve_x.interval(s_k);
      tangent = Vec2(px[i + 1] - px[i], py[i + 1] - py[i]);
    }
    tangent.normalize();
    out.normal[k] = outward * Vec2(tangent(1), -tangent(0));
  }
  out.count = samples;
  return Status::kOk;
}

}  // namespace reference
}  // namespace moccd
