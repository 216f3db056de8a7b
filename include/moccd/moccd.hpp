// The Multiocular Contracting Curve Density estimator (paper section 3.2, Algorithm 1).
//
// Given up to capacity::kMaxCameras calibrated grey-scale images and a Gaussian prior on phi, it fits
// the projected hand-forearm contour to all images at once: per camera, local grey-value statistics
// of both sides of the curve (Hanek and Beetz's CCD); then one Gauss-Newton step over the data terms
// of every camera and the prior (Eq. 3); then the covariance contracts and the window shrinks.
//
// All storage lives inside the object, sized by capacity.hpp; fit() never allocates.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/contour.hpp"
#include "moccd/image.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/moccd_params.hpp"
#include "moccd/pixel_sums.hpp"
#include "moccd/rig.hpp"
#include "moccd/status.hpp"
#include "moccd/types.hpp"

namespace moccd {

// Why a fit is not usable. kNone means it converged or ran out of iterations with a sane result.
enum class FitFailure : std::uint8_t {
  kNone = 0,
  kNoCameras,           // no camera had an image this frame
  kContourOutside,      // too few sample points fall inside any image
  kDegenerateGeometry,  // the model cannot be projected (limb at a camera, behind it, ...)
  kDegenerateHessian,   // the normal equations could not be factorised
  kNoImageInformation,  // the images do not constrain phi (flat, or no contrast across the curve)
  kSaturated,           // too many pixels near the curve are clipped
  kNonFinite,           // a non-finite number appeared in the input or the iteration
  kBadPrior,            // the prior covariance is not positive definite
};
const char* fit_failure_name(FitFailure failure);

struct MoccdResult {
  Phi mean = Phi::Zero();     // m_phi
  PhiCov cov = PhiCov::Zero();  // Sigma_phi
  int iterations = 0;
  bool converged = false;     // the step fell below the threshold before max_iterations
  FitFailure failure = FitFailure::kNone;
  bool usable() const { return failure == FitFailure::kNone; }

  // Quality figures for the Winner-Takes-All (each defined where it is computed, in moccd.cpp).
  Real confirmation = 0;  // share of valid sample points whose local edge sits on the curve, 0..1
  Real separation = 0;    // mean Fisher separation of the two sides' grey values along the curve
  Real cost = 0;          // -2 ln of the posterior at the final mean (data terms + prior)
  Real information = 0;   // trace(H_data * Sigma_prior): how much the images constrain phi

  std::uint8_t camera_mask = 0;  // bit c set: camera c contributed to the fit
  int cameras_used = 0;
  int valid_samples[capacity::kMaxCameras] = {};
  int saturated_pixels = 0;
};

// Cache-line aligned (and so a whole number of lines long): the tracker keeps its instances side by
// side and runs them on different threads, and an instance's last bytes (the normal equations,
// written for every sample point) must not share a line with the next one's first (its parameters,
// read for every pixel).
class alignas(64) Moccd {
 public:
  // Init only: validates the parameters and sizes the work. The person's lengths are fixed for a
  // track (paper: only forearm and hand lengths and a coarse pose are given).
  Status configure(const MoccdParams& params, const PersonDimensions& person, Message& error);

  // One MOCCD fit. images[c] is camera c's image this frame; an invalid view (pixels == nullptr)
  // leaves the camera out of the sum. Never allocates, never returns NaN: a failed fit says why.
  const MoccdResult& fit(const Rig& rig, const ImageView images[], const Phi& prior_mean,
                         const PhiCov& prior_cov);

  // Diagnostics for tests and tools: the data part of the normal equations at `at` (gradient and
  // Gauss-Newton Hessian of half the data cost), and the data cost with everything but the curve
  // position frozen at that evaluation (see frozen_data_cost in moccd.cpp).
  struct Linearisation {
    Real cost = 0;
    Phi gradient = Phi::Zero();
    PhiCov hessian = PhiCov::Zero();
  };
  FitFailure linearise(const Rig& rig, const ImageView images[], const Phi& at, const PhiCov& cov,
                       Linearisation& out);
  Real frozen_data_cost(const Rig& rig, const Phi& at) const;

  const MoccdResult& result() const { return result_; }
  const MoccdParams& params() const { return params_; }
  const CameraContour& contour(int camera) const { return contours_[camera]; }

 private:
  // Grey-value statistics of both sides at one sample point (Hanek's local statistics).
  struct SideStats {
    bool valid;              // both sides had pixels
    Real mean_out, mean_in;  // side 1 (out of the silhouette, d > 0) and side 2 (the limb)
    Real var_out, var_in;
  };
  // Raw weighted moments of both sides at one sample point, before smoothing along the curve:
  // sum w, sum w I and sum w I^2 of the outer side, then of the inner side.
  enum MomentSum { kOutW, kOutWI, kOutWII, kInW, kInWI, kInWII, kMomentSums };
  using MomentSums = Eigen::Array<Real, kMomentSums, 1>;
  // What one camera's pixels say in one iteration; its sample points' sums are in normal_sums_.
  struct CameraTerms {
    Real cost;
    int valid_samples;
  };
  // One sample point's pixels reduced to two scalars: the information along the normal,
  // sum (dm_v/dd)^2 / s_v, and the pull, sum (dm_v/dd)(I_v - m_v) / s_v. pull / information is
  // the displacement (px) this point alone asks of the curve.
  struct NormalSums {
    bool used;
    Real information, pull;
    Real weight;  // robust weight of the last assembly, 0..1
  };

  static int camera_count(const Rig& rig);
  FitFailure evaluate(const Rig& rig, const ImageView images[], const Phi& mean, const PhiCov& cov,
                      bool with_cost);
  bool sample_normals(int camera, const ImageView& image, const PhiCov& cov, int* saturated,
                      int* sampled);
  struct WindowWeights;  // below, with the storage
  Real quantised_sigma(Real sigma) const;
  int half_window_of(Real sigma) const;
  // h: half_window_of(sigma), which the caller has.
  void compute_window_weights(Real sigma, int h, WindowWeights& out) const;
  void local_statistics(int camera);
  void accumulate(int camera, bool with_cost, CameraTerms& terms);
  void assemble_normal_equations(const Rig& rig);
  Real confirmation_of(int camera) const;
  Real separation_of(int camera) const;
  void clamp_to_model_range(Phi& phi) const;

  MoccdParams params_;
  Real window_reach_ = 0;  // sqrt(2 gamma2): the distance weight's reach in units of sigma_hat
  Real log_sigma_step_ = 0;  // ln(1 + sigma_quantum), 0 when sigma is not quantised
  Real distance_cut_ = 0;  // exp(-gamma2): what the distance weight subtracts
  PersonDimensions person_{};
  LimbContour limb_;
  MoccdResult result_;

  // Weights of the smoothing along the curve, exp(-|i| / smoothing_samples) at reach + i for
  // i = -reach..reach.
  Real smoothing_kernel_[2 * capacity::kMaxSamplePoints - 1] = {};
  int smoothing_reach_ = 0;

  CameraContour contours_[capacity::kMaxCameras];
  // Per sample point: uncertainty along the normal (px), window half-length (samples), and the
  // sampled grey values (normalised to 0..1; negative = outside the image or saturated).
  Real sigma_[capacity::kMaxCameras][capacity::kMaxSamplePoints];
  int half_window_[capacity::kMaxCameras][capacity::kMaxSamplePoints];
  float profile_[capacity::kMaxCameras][capacity::kMaxSamplePoints]
                [capacity::kMaxPixelsPerNormal];
  // The weights of one window along a normal, which depend on its sigma alone (h follows from
  // sigma): per pixel j = -h..h (at kMaxHalfWindow + j) the fuzzy assignment a = Phi(j / sigma),
  // its density, and the pixel's weights in the statistics of the outer and the inner side.
  // Shared by local_statistics and accumulate.
  static constexpr int kMaxHalfWindow = (capacity::kMaxPixelsPerNormal - 1) / 2;
  struct WindowWeights {
    Real sigma = 0;  // 0: not computed (sigma >= min_sigma_px > 0)
    int h = 0;
    PixelReal assignment[capacity::kMaxPixelsPerNormal];
    PixelReal density[capacity::kMaxPixelsPerNormal];
    PixelReal w_out[capacity::kMaxPixelsPerNormal];
    PixelReal w_in[capacity::kMaxPixelsPerNormal];
    // Every pixel whose density is not 0 lies in j = first_slope..last_slope.
    int first_slope = 0, last_slope = 0;
  };
  // The distance of pixel j from its sample point along the normal, j pixel_step, at
  // kMaxHalfWindow + j: computed once by configure() for the pixel loops (the same product).
  Real pixel_offset_[capacity::kMaxPixelsPerNormal] = {};
  // Most sample points of a fit share a sigma (over half of them sit at the clamp min_sigma_px once
  // the covariance has contracted), so each distinct sigma is computed once: entries 0 and 1 are
  // those of min_sigma_px and max_sigma_px, computed by configure(); the others belong to the
  // camera being evaluated, and a sample point with the sigma of the one before shares its entry.
  static constexpr int kFixedWindowWeights = 2;
  WindowWeights window_weights_[kFixedWindowWeights + capacity::kMaxSamplePoints];
  int weights_of_[capacity::kMaxSamplePoints];  // sample point -> entry of window_weights_
  MomentSums moments_[capacity::kMaxSamplePoints];
  SideStats stats_[capacity::kMaxCameras][capacity::kMaxSamplePoints];
  NormalSums normal_sums_[capacity::kMaxCameras][capacity::kMaxSamplePoints];
  Real displacement_scratch_[capacity::kMaxCameras * capacity::kMaxSamplePoints];
  // assemble_normal_equations' rank-1 terms: each used sample point's row -n^T J, and the same
  // times the point's weight and information.
  Real hessian_rows_[capacity::kMaxCameras * capacity::kMaxSamplePoints][kPhiDim];
  Real hessian_scaled_rows_[capacity::kMaxCameras * capacity::kMaxSamplePoints][kPhiDim];
  bool camera_active_[capacity::kMaxCameras] = {};
  PhiCov data_hessian_ = PhiCov::Zero();
  Phi data_gradient_ = Phi::Zero();
  Real data_cost_ = 0;
};

}  // namespace moccd
