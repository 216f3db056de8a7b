// The model's projected contour without Jacobians: the same curve as LimbContour::compute (the 13
// outline points of limb_outline(), projected, Akima over cumulative chord length, K samples at
// equal relative arc length, outward normals), on plain Reals. The particle filter evaluates it
// for 10000 particles a frame and needs no derivatives; the dual-number version would cost about
// ten times more.
#pragma once

#include "moccd/camera.hpp"
#include "moccd/capacity.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/status.hpp"
#include "moccd/types.hpp"

namespace moccd {
namespace reference {

struct CurvePoints {
  int count = 0;
  Vec2 point[capacity::kMaxSamplePoints];
  Vec2 normal[capacity::kMaxSamplePoints];  // unit, out of the silhouette
};

// kOk, or the status LimbContour::compute would give for the geometry (kDegenerate, kMissing when
// a control point is beyond the valid radius). Samples outside the image are kept: the caller
// decides what an outside point observes. samples in [2, capacity::kMaxSamplePoints].
Status curve_points(const Phi& phi, const PersonDimensions& person, const Camera& camera,
                    int samples, CurvePoints& out);

}  // namespace reference
}  // namespace moccd
