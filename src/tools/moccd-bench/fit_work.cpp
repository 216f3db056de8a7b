#include "fit_work.hpp"

#include <algorithm>
#include <cmath>

namespace moccd {
namespace bench {

long sampled_pixels(const MoccdParams& params, const LimbContour& limb, const Rig& rig,
                    const ImageView images[], const Phi& mean, const PhiCov& cov) {
  const Real reach = std::sqrt(2 * params.gamma2);
  long pixels = 0;
  CameraContour contour;
  for (int c = 0; c < rig.camera_count && c < capacity::kMaxCameras; ++c) {
    if (!images[c].valid() || !ok(limb.compute(mean, rig.cameras[c], contour))) continue;
    for (int k = 0; k < contour.sample_count; ++k) {
      const ContourSample& s = contour.samples[k];
      if (!s.valid) continue;
      const Row9 row = s.normal.transpose() * s.jacobian;
      const Real variance = row * cov * row.transpose();
      const Real sigma =
          std::clamp(std::sqrt(std::max<Real>(0, variance)), params.min_sigma_px, params.max_sigma_px);
      const Real sigma_hat = params.gamma3 * sigma + params.gamma4;
      const int h = std::clamp(static_cast<int>(std::ceil(reach * sigma_hat / params.pixel_step)),
                               params.min_half_window, params.max_half_window);
      pixels += 2 * h + 1;
    }
  }
  return pixels;
}

FitWork fit_work(const MoccdParams& params, const PersonDimensions& person, const Rig& rig,
                 const ImageView images[], const Phi& prior_mean, const PhiCov& prior_cov,
                 Moccd& scratch) {
  FitWork work;
  Message error;
  LimbContour limb;
  if (!ok(scratch.configure(params, person, error)) ||
      !ok(limb.configure(person, params.samples_per_camera, error))) {
    return work;
  }
  const MoccdResult full = scratch.fit(rig, images, prior_mean, prior_cov);
  if (!full.usable()) return work;
  work.usable = true;
  work.iterations = full.iterations;
  work.evaluations = full.iterations + 1;
  work.pixels = sampled_pixels(params, limb, rig, images, prior_mean, prior_cov);
  for (int i = 1; i <= full.iterations; ++i) {
    MoccdParams fixed = params;
    fixed.min_iterations = i;
    fixed.max_iterations = i;
    scratch.configure(fixed, person, error);
    const MoccdResult& stopped = scratch.fit(rig, images, prior_mean, prior_cov);
    work.pixels += sampled_pixels(params, limb, rig, images, stopped.mean, stopped.cov);
    if (i == full.iterations) work.replay_matches = stopped.mean == full.mean && stopped.cov == full.cov;
  }
  return work;
}

}  // namespace bench
}  // namespace moccd
