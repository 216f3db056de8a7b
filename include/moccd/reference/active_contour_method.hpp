// Reference method `ac` of the paper's comparison (section 5.2, its reference [6]): 3D active
// contours after d'Angelo, Wöhler and Krüger (2004), a 3D model curve projected into all cameras
// and moved to minimise an edge energy summed over the cameras plus internal (continuity and
// curvature) terms, "extended by a tracking system using the same three Kalman Filter framework as
// for the MOCCD".
//
// The energy of phi, over the K samples c_k of the projected curve of each active camera
// (N = K times the active cameras):
//   E = (1/N) sum_c sum_k [ -G_c(c_k) ]                                    edge energy
//     + w_cont (1/N) sum_c sum_k ( |c_k+1 - c_k| / d_c - 1 )^2             continuity
//     + w_curv (1/N) sum_c sum_k | c_k+1 - 2 c_k + c_k-1 |^2 / d_c^2       curvature
// G_c is the gradient magnitude of image c smoothed by a Gaussian of a fixed scale (share of full
// scale per pixel, bilinear, 0 outside the image; coarse to fine over a fixed list of scales); d_c is the mean sample spacing of camera c's
// curve. The internal terms are those of the greedy snake of Williams and Shah (1992), divided by
// d_c so that they do not depend on the curve's size in the image: the continuity term keeps the
// samples evenly spaced, the curvature term penalises bending, on the projected samples.
//
// Minimisation over the 9 parameters with the contour's exact Jacobians J_k = d c_k / d phi:
// Newton steps along the normals n_k, with the Hessian of the edge term approximated by
// sum_k max(-d2G/dn2, curvature_floor) J_k^T n_k n_k^T J_k, the gradient -dG/dn n_k^T J_k (both
// from central differences of G along the normal), plus Gauss-Newton terms of the internal
// residuals; Levenberg damping, a trust region on the largest motion of a sample along its normal,
// and a backtracking line search on E. Stops when no sample moves more than step_tolerance_px.
//
// Tracking: a bank of KinematicFilters (CA, CV, CP by default) whose predictions start one fit
// each; Winner-Takes-All between the fits on (i) confirmation = -E at the end of the fit, (ii) the
// Mahalanobis distance of the fit from its start under prediction_sigma (one covariance for all, as
// in the MOCCD tracker, so no filter looks closer by being less certain), (iii) separation = the
// mean of G over the samples inside the images; every filter is updated with the winner, with the
// fixed measurement noise of KinematicNoise (active contours give no covariance of their own).
//
// No loss detection beyond the fit itself (the reference method has none): a fit is usable when it
// is finite and has at least min_valid_samples samples inside the images; then pose_valid is true
// and the state kTracking. A frame without a usable fit gives state kLost and pose_valid false,
// reports the prediction, and restarts the filters at the last estimate (no prediction next frame).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "moccd/contour.hpp"
#include "moccd/kinematic_filter.hpp"
#include "moccd/reference/gradient_image.hpp"
#include "moccd/tracking_method.hpp"
#include "moccd/winner_takes_all.hpp"

namespace moccd {

struct ActiveContourParams {
  // The bank, in order, as the MOCCD tracker's default (the paper's best variant).
  MotionModel models[capacity::kMaxFilters] = {MotionModel::kConstantAcceleration, MotionModel::kConstantVelocity,
                                               MotionModel::kConstantPosition};
  int model_count = 3;
  KinematicNoise noise;
  WtaParameters wta;

  // Samples per camera: as the MOCCD (MoccdParams::samples_per_camera), one every 12 to 20 px.
  int samples_per_camera = 48;

  // The fixed scales of the edge energy, coarse to fine (scale-space continuation, the usual way to
  // give a snake a capture range): each fit runs at every scale in turn, starting from the result
  // of the previous one. The smoothed edge pulls a curve in from about 2 sigma away: 6 px captures
  // a start 10 to 15 px off (a coarse initial pose, a misprediction of a few cm), and is still
  // narrow enough not to merge the two sides of a forearm 20 to 25 px wide at 1.75 m; 2 px then
  // places the curve on the edge. The scales are the same on every image and every sample point:
  // unlike the MOCCD, nothing adapts to the spatial scale of the edge at hand.
  static constexpr int kMaxScales = 3;
  Real scales_px[kMaxScales] = {6.0, 2.0, 0.0};
  int scale_count = 2;

  // Internal energy weights (dimensionless terms against an edge energy in share of full scale
  // per pixel). The model's shape already makes the curve continuous and smooth, so the internal
  // terms only break ties that the edges leave open; at these weights they are about 5 % of the
  // edge energy of a silhouette of contrast 0.35 blurred at 2 px (measured on the test scene:
  // mean edge term -0.04, internal terms about 0.002).
  Real continuity_weight = 0.01;
  Real curvature_weight = 0.01;

  // Newton iterations per fit, and the stop: no sample moves more than this along its normal.
  int max_iterations = 30;
  Real step_tolerance_px = 0.05;
  // No step moves a sample more than this along its normal (trust region): about the capture range
  // of the smoothed edge (2 sigma), beyond which the local model of G says nothing.
  Real max_step_px = 4.0;
  // Floor of the edge term's curvature along the normal, per px^2 (share of full scale per px
  // per px^2): where G is flat or concave the Newton step would be unbounded; with this floor a
  // slope of 0.01 per px moves a sample by at most 1 px.
  Real curvature_floor = 0.01;
  // Levenberg damping: lambda times the diagonal of the Hessian, plus a tiny ridge for the
  // directions the edges do not constrain at all (e.g. the position of the elbow along the arm).
  Real damping = 1e-3;
  int max_backtracks = 6;

  // A fit needs this many samples inside the images.
  int min_valid_samples = 12;

  // WTA criterion (ii) and the filters' initial uncertainty: the MOCCD tracker's prior_sigma and
  // initial_sigma (TrackerConfig), the same framework. Constant: the tracker's prior narrows only
  // above 15 fps (prior_frame_interval), and the comparison of docs/results.md runs at 15 fps.
  Phi prediction_sigma = per_parameter(kinematic_defaults::kPredictionSpread);
  Phi initial_sigma = (Phi() << 0.05, 0.05, 0.05, 0.2, 0.2, 0.2, 0.2, 0.008, 0.008).finished();

  Real nominal_frame_interval = 1.0 / 25.0;  // s, when timestamps are missing or not increasing
};

// One fit's outcome.
struct ActiveContourFit {
  Phi phi = Phi::Zero();
  Real energy = 0;       // E at the end
  Real separation = 0;   // mean G over samples inside the images
  int valid_samples = 0;
  int iterations = 0;
  bool converged = false;
  bool usable = false;
  std::uint8_t cameras_used = 0;
};

class ActiveContourMethod : public TrackingMethod {
 public:
  explicit ActiveContourMethod(const ActiveContourParams& params);

  Status init(const Rig& rig, const PersonDimensions& person, const Phi& initial_pose,
              std::uint8_t camera_mask, std::string& error) override;
  Status step(std::uint64_t frame_index, std::uint64_t timestamp_ns, const ImageView images[],
              TrackOutput& out) override;
  const char* name() const override { return "ac"; }

  // The energy minimisation alone from `start` at every scale in turn, on the gradients of the
  // last step (or of set_images()); public for tests.
  ActiveContourFit fit(const Phi& start) const;
  // The minimisation at one scale (index into scales_px).
  ActiveContourFit fit_at_scale(const Phi& start, int scale) const;
  // The energy of phi and its parts (edge, internal) at one scale.
  Real energy(const Phi& phi, int scale, Real* edge, Real* internal, Real* separation, int* valid,
              std::uint8_t* cameras) const;
  // Prepares the smoothed gradients of these images (what step() does first).
  void set_images(const ImageView images[]);

  const ActiveContourParams& params() const { return params_; }
  const ActiveContourFit& last_fit(int i) const { return fits_[i]; }
  const Phi& start_of(int i) const { return start_[i]; }

 private:
  struct Linearisation;
  bool linearise(const Phi& phi, int scale, Linearisation& lin) const;

  ActiveContourParams params_;
  Rig rig_;
  PersonDimensions person_{0, 0};
  std::uint8_t camera_mask_ = 0;
  LimbContour contour_;
  KinematicFilter filters_[capacity::kMaxFilters];
  Phi start_[capacity::kMaxFilters];
  ActiveContourFit fits_[capacity::kMaxFilters];
  PhiCov initial_cov_ = PhiCov::Zero();
  reference::GradientImage gradients_[ActiveContourParams::kMaxScales][capacity::kMaxCameras];
  bool camera_active_[capacity::kMaxCameras] = {};
  std::vector<float> scratch_;
  Phi last_estimate_ = Phi::Zero();
  bool fresh_start_ = true;
  bool have_timestamp_ = false;
  std::uint64_t last_timestamp_ns_ = 0;
};

// The `ac` method of moccd-eval.
std::unique_ptr<TrackingMethod> make_active_contour_method(const ActiveContourParams& params);

}  // namespace moccd
