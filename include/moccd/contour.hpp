// The model's contour in one camera (paper, section 4.1): the 13 outline points of limb_outline()
// projected with the camera (distortion included), an Akima curve through them over cumulative
// chord length, and K samples along it, each with its outward normal and its exact 2x9 Jacobian
// d pixel / d phi (forward-mode dual numbers through model, projection and Akima).
#pragma once

#include "moccd/camera.hpp"
#include "moccd/capacity.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/status.hpp"
#include "moccd/types.hpp"

namespace moccd {

namespace contour_limits {
// Successive projected control points closer than this (pixels) count as coincident: the chord
// parameterisation needs strictly increasing arc length, and the Akima slopes divide by chords.
inline constexpr Real kMinChordPx = 1e-3;
// A silhouette whose closed control polygon (closed at the elbow) encloses less than this (square
// pixels) has collapsed: its orientation, and so the outward side, is not defined.
inline constexpr Real kMinAreaPx2 = 1.0;
}  // namespace contour_limits

struct ContourSample {
  Vec2 point;        // pixel, distorted image coordinates
  Vec2 normal;       // unit normal, pointing out of the limb's silhouette
  Mat2x9 jacobian;   // d point / d phi
  Real arc_length;   // pixels along the curve from its start
  Real width_px;     // the model's projected width across the limb here (0 at the fingertip)
  bool valid;        // false: projection failed or the point is outside the image
};

struct CameraContour {
  Status status = Status::kOk;  // kDegenerate (limb points at the camera, coincident control points, ...) or kMissing (nothing visible)
  int sample_count = 0;
  ContourSample samples[capacity::kMaxSamplePoints];
  Vec2 control_points[capacity::kOutlinePoints];
  Real length_px = 0;
};

class LimbContour {
 public:
  static constexpr int kMinSamples = 2;  // both ends of the curve

  // Init only. samples_per_camera in [kMinSamples, capacity::kMaxSamplePoints]; positive, finite
  // lengths. The hand's outline is the paper's unless given.
  Status configure(const PersonDimensions& person, int samples_per_camera, Message& error);
  Status configure(const PersonDimensions& person, int samples_per_camera, HandOutline outline, Message& error);

  // No heap. Degenerate geometry (limb pointing at the camera, a point behind the camera,
  // coincident control points) never produces NaN silently: it sets out.status and returns it.
  // kMissing when a control point lies beyond the camera's valid radius (the limb leaves the field
  // the calibration describes) or when no sample falls inside the image. Samples outside the
  // image are marked invalid, not dropped. kInvalidArgument for a non-finite phi, an
  // uninitialised camera, or before configure().
  //
  // Sample k sits at arc length s_k = S k / (K - 1) of the curve's total chord length S, both ends
  // included. Its Jacobian holds the relative position s_k / S fixed: as phi moves, the samples
  // slide with the curve, so the Jacobian describes how the curve moves, and the curve's
  // lengthening is shared over all samples instead of piling up at its end.
  //
  // The outward normal: the tangent (dx/ds, dy/ds) turned by 90 degrees, on the side given by the
  // orientation of the control polygon closed at the elbow. For an outline of +/- r about an axis
  // that polygon's signed area is about 2 r L (L the projected length), so its sign changes only
  // when the silhouette collapses (then kDegenerate), never by noise or a bent wrist.
  // Where hand and forearm overlap in the image (a bent wrist, a foreshortened forearm) the
  // outline curls over itself; the samples there keep correct local normals, but beyond them
  // lies the other part of the limb (an occlusion edge, not the silhouette).
  // tests/geometry/test_contour.cpp measures how often (NormalsPointOutOfTheSilhouette).
  Status compute(const Phi& phi, const Camera& camera, CameraContour& out) const;

  // Just the 13 3D outline points for a camera, for drawing and tests.
  Status outline_3d(const Phi& phi, const Vec3& camera_center_world, Vec3 out[capacity::kOutlinePoints]) const;

  const PersonDimensions& person() const { return person_; }
  HandOutline outline() const { return outline_; }
  int samples_per_camera() const { return samples_; }

 private:
  PersonDimensions person_{0, 0};
  HandOutline outline_ = HandOutline::kPaper;
  int samples_ = 0;
};

}  // namespace moccd
