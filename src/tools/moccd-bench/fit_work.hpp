// The work of a MOCCD fit in pixels, counted outside the fit (the MOCCD exposes no counter): every
// evaluation visits 2 h_k + 1 window pixels along the normal of every valid sample point of every
// camera with an image, h_k from the curve's uncertainty under the covariance of that iteration
// (pixels outside the image or beyond the limb's far side are visited and skipped). The
// iterates of a fit are replayed by fits with a fixed number of iterations (the loop is
// deterministic, so a fit stopped after i iterations has the mean and covariance the full fit used
// in iteration i + 1).
#pragma once

#include "moccd/contour.hpp"
#include "moccd/image.hpp"
#include "moccd/moccd.hpp"
#include "moccd/rig.hpp"

namespace moccd {
namespace bench {

// Pixels one evaluation at (mean, cov) samples. Mirrors the window of Moccd::sample_normals:
// h = clamp(ceil(sqrt(2 gamma2) (gamma3 sigma + gamma4) / pixel_step), min, max) with
// sigma = clamp(sqrt(n^T J cov J^T n), min_sigma_px, max_sigma_px). With min_half_window ==
// max_half_window it is simply 2 h + 1 per valid sample point.
long sampled_pixels(const MoccdParams& params, const LimbContour& limb, const Rig& rig,
                    const ImageView images[], const Phi& mean, const PhiCov& cov);

struct FitWork {
  bool usable = false;  // the fit ran to its end without a failure
  int iterations = 0;
  int evaluations = 0;  // iterations + the final evaluation of the quality figures
  long pixels = 0;      // sampled over all evaluations
  // The replay's last fit (stopped after `iterations`) ended where the full fit did: the replayed
  // iterates are the full fit's.
  bool replay_matches = false;
};

// The work of moccd.fit(rig, images, prior_mean, prior_cov) under moccd's parameters. Uses
// `scratch` (configured with the same person) for the replay.
FitWork fit_work(const MoccdParams& params, const PersonDimensions& person, const Rig& rig,
                 const ImageView images[], const Phi& prior_mean, const PhiCov& prior_cov,
                 Moccd& scratch);

}  // namespace bench
}  // namespace moccd
