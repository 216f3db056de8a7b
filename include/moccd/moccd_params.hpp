// Every tuning parameter of the MOCCD, with its default and the reason for it. The loop uses no
// other constants. Grey values are normalised to 0..1 (divided by the image's max_value), lengths
// along the normal are in pixels, angles in radians, lengths in metres.
#pragma once

#include "moccd/limb_model.hpp"
#include "moccd/types.hpp"

namespace moccd {

struct MoccdParams {
  // The hand's outline: the paper's flat hand with the fingers together, or a pointing hand for a
  // task known to point (limb_model::kPointingSections gives the measurements for and against).
  // The tracker is not told the hand's configuration, and letting the bank choose between the two
  // outlines did not pick the right one (docs/moccd.md), so it is a deployment's choice.
  HandOutline hand_outline = HandOutline::kPaper;

  // Sample points along the projected contour of each camera. 48 over a curve of some 600 to 900 px
  // (a forearm and hand at 0.85 to 1.75 m in VGA) is one every 12 to 20 px: dense enough that the
  // smoothed statistics stay local. The cost grows linearly with it (docs/performance.md: a fit of
  // 20 iterations over three cameras takes about 3.4 ms on the build host).
  int samples_per_camera = 48;

  // Pixels are sampled along each normal at this spacing (bilinear interpolation).
  Real pixel_step = 1.0;

  // Window along the normal: half-length h = min(max_half_window, sqrt(2 gamma2) sigma_hat), the
  // distance at which Hanek's distance weight reaches zero. It shrinks as Sigma contracts.
  int max_half_window = 40;  // px; 2 h + 1 <= capacity::kMaxPixelsPerNormal
  int min_half_window = 4;   // px; keeps a few pixels of each side even when Sigma is tiny

  // Inner side of the window: the pixels inside the silhouette reach at most this share of the
  // model's projected width at the sample point (ContourSample::width_px), at least
  // min_inner_reach_px. A forearm 1.75 m away is only 15 to 25 px wide, less than a window, and
  // beyond its far edge lies background that is neither side of this edge. 0.8 leaves room for a
  // limb somewhat narrower than the model; 0 lets the window run its full length.
  Real inner_reach_of_width = 0.8;
  Real min_inner_reach_px = 3.0;

  // Uncertainty of the curve along the normal, sigma = sqrt(n^T J Sigma J^T n), is clamped to this
  // range: below 0.5 px the erf assignment is sharper than the optics (blur, antialiasing).
  Real min_sigma_px = 0.5;
  Real max_sigma_px = 20.0;
  // 0: sigma is used as computed. q > 0 (up to 0.5): sigma is rounded to the log grid
  // min_sigma_px (1+q)^i, so that sample points with nearly the same sigma share one set of window
  // weights. q = 0.01 / 0.02 cut the instructions a window pixel an iteration by 5.3 / 11.0 %. On
  // the 80-sequence ranking suite 0.01 raised the frames valid while 12 cm off and 0.02 showed no
  // difference (docs/moccd.md, "Ranking changes"); 0 stays, because the exact fit meets the
  // 10 ns budget without it and changing it would move every golden and committed figure.
  Real sigma_quantum = 0;

  // Hanek and Beetz (IJCV 2004): gamma1 = 0.5 keeps only pixels confidently on a side for its
  // statistics; gamma2 = 4 cuts the distance weight; sigma_hat = gamma3 sigma + gamma4 widens the
  // statistics window beyond the uncertainty so both sides have enough pixels (gamma3 = 4 as in
  // the public CCD implementations). gamma4 = 2 px keeps the window from collapsing at the end of
  // a fit; more would let the inner window cross a forearm only 20 px wide at 1.75 m.
  Real gamma1 = 0.5;
  Real gamma2 = 4.0;
  Real gamma3 = 4.0;
  Real gamma4 = 2.0;  // px

  // Smoothing of the local moments along the curve: exponential kernel over neighbouring sample
  // points, exp(-|i - j| / smoothing_samples), truncated at 3 scales. Hanek's "self-adapting
  // separation criterion": local enough for changing background, stable against single clutter.
  Real smoothing_samples = 1.5;

  // Regularising variance added to each side's variance (normalised grey units squared): sensor
  // noise of about 1 % of full scale, so a perfectly flat side does not give an infinite weight.
  Real variance_floor = 1e-4;

  // Robust weighting of the sample points (see assemble_normal_equations in moccd.cpp): Tukey's
  // biweight with c = robust_tukey_c times the robust scale of the points' displacements (1.4826
  // times their median, at least robust_min_scale_px); 4.685 is the usual choice (95 % efficiency
  // under Gaussian noise). Off by default (Hanek's plain CCD): at c = 4.685 the 60-frame ranking
  // suite loses fewer frames, but the 120-frame standard suite drifts more (frames within 12 cm
  // 0.671 -> 0.557, valid while more than 12 cm off 95 -> 236; docs/moccd.md, "Tukey's biweight
  // and the suites' lengths"), so it stays a parameter to try on real footage. The floor keeps a
  // converged fit, whose displacements are all tiny, from rejecting points for sub-pixel noise.
  Real robust_tukey_c = 0;
  Real robust_min_scale_px = 1.0;

  // Covariance contraction Sigma <- c Sigma + (1 - c) H^-1 (Hanek: c = 0.25).
  Real contraction = 0.25;

  // Iterations: stop when the step is small relative to the covariance, sqrt(dm^T Sigma^-1 dm) <
  // step_tolerance, after at least min_iterations; stop anyway after max_iterations.
  int min_iterations = 3;
  int max_iterations = 20;
  Real step_tolerance = 0.05;

  // A Gauss-Newton step longer than this (Mahalanobis, under the prior covariance) is shortened to
  // it: far from the optimum the linearisation overshoots. Measured under the prior, not under the
  // contracted Sigma, so that a covariance that contracted early cannot freeze the mean.
  Real max_step_mahalanobis = 1.0;

  // A camera takes part only with at least this many valid sample points; a fit needs this many in
  // total, or the contour is deemed outside the images.
  int min_valid_samples_per_camera = 8;
  int min_valid_samples_total = 12;

  // Pixels at or above this share of full scale are clipped: they are left out of the statistics.
  // A fit fails as saturated when more than max_saturated_share of its window pixels are clipped.
  Real saturation_level = 0.995;
  Real max_saturated_share = 0.5;

  // The images must add at least this much information, trace(H_data * Sigma_prior), and the two
  // sides must differ by at least min_separation pooled standard deviations on average (see
  // MoccdResult::separation), or the fit reports that the images do not constrain phi. On a view
  // without an edge the separation is noise, below 0.1; a real silhouette gives several units.
  Real min_information = 1.0;
  Real min_separation = 0.5;

  // Confirmation measurement: a sample point confirms the fit when the best step edge along its
  // normal lies within confirm_tolerance_px of the curve and explains the profile better than a
  // single grey level by at least confirm_min_gain (log-likelihood ratio per pixel).
  Real confirm_tolerance_px = 1.5;
  int confirm_search_px = 8;
  Real confirm_min_gain = 0.1;

  // Physical range of the radii in phi (metres): a wrist narrower than 1.5 cm or an elbow wider than
  // 9 cm is not a human forearm; the estimate is clamped into this range after each step.
  Real min_radius = 0.015;
  Real max_radius = 0.09;

  // Anatomical range of the wrist (radians): the angle between the forearm and hand axes is
  // clamped to it at the start of a fit and after each step, by turning the hand towards the
  // forearm. Normal active ranges
  // are about 80 degrees of flexion, 70 of extension and 20 to 30 of radial and ulnar deviation;
  // 85 degrees leaves room for the model's hand axis (wrist to fingertip), which a curled hand
  // bends further than its metacarpals. Without it a fit can fold the hand back along the forearm
  // onto a clutter edge, a pose no person can take (on the rendered standard suite 116 of 1680
  // frames of the three-filter tracker ended bent by 150 degrees or more, all of them more than
  // 12 cm off). 0 turns the limit off.
  Real max_wrist_bend = 1.4835;  // 85 degrees
};

}  // namespace moccd
