// Reference method `pf` of the paper's comparison (section 5.2, its reference [3]): a curve model
// tracked by a particle filter, CONDENSATION (Isard and Blake, "CONDENSATION - conditional density
// propagation for visual tracking", IJCV 29(1), 1998), extended to 3D as the paper describes: each
// particle is a full parameter vector phi (9 DOF), its 3D model curve is projected into every
// enabled camera, and its weight is the product of the contour observation likelihoods of all
// cameras.
//
// One frame (select, predict, measure, estimate):
// 1. Select: systematic resampling of the previous frame's weighted particles (none on the first
//    frame, where the particles are the prior around the initial pose).
// 2. Predict: constant position with Gaussian diffusion (a random walk). Its spread per frame is
//    the motion of one frame at a typical fast rate, scaled by sqrt(dt / nominal frame interval).
// 3. Measure: per camera, the Sobel gradient of the image once; per particle and camera, K sample
//    points of the projected curve; along each sample point's normal, within +/- h pixels, the grey
//    value edges are the local maxima of the directional derivative along the normal above a fixed
//    threshold; the nearest one, at distance nu, gives the factor of Isard and Blake's likelihood
//    with clutter, 1 + exp(-nu^2 / (2 sigma^2)) / (sqrt(2 pi) sigma alpha), and 1 when there is
//    none. The log-likelihood is the sum of the logs over sample points and cameras. Particles
//    whose radii leave the plausible range get weight 0 (a uniform prior over that range).
// 4. Estimate: the weighted mean of the particles, angles averaged on the circle; phi_cov is the
//    weighted covariance of the particles, point_cov that of their p1, p2, p3.
//
// The method has no loss detection (neither has the paper's reference method): pose_valid is true
// on every frame and the state is always kTracking. TrackOutput fields with a MOCCD meaning are
// used as follows: confirmation = effective sample size / particles (1 / sum w^2 / N), separation =
// the share of the estimate's sample points that found an edge, iterations = 1, winner = -1.
//
// Deterministic: one seeded generator draws every random number in the calling thread; the
// likelihoods, computed in parallel by a fixed pool of threads, do not depend on the thread count.
// Not for the firmware loop: it allocates at init and per frame (gradient images).
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "moccd/reference/curve_points.hpp"
#include "moccd/reference/gradient_image.hpp"
#include "moccd/reference/thread_pool.hpp"
#include "moccd/tracking_method.hpp"

namespace moccd {

struct ParticleFilterParams {
  // The paper: "we used 10000 particles at 9 DOF".
  int particles = 10000;

  // Sample points along each camera's projected curve. 32 over a curve of 600 to 900 px is one
  // every 20 to 30 px, about the spacing Isard and Blake use; the likelihood cost is linear in it.
  int samples_per_camera = 32;

  // Edge search along each normal, +/- this many pixels. 15 px is 3 to 6 cm at 0.85 to 1.75 m in
  // VGA, the spread of the particles after one frame of diffusion: a particle that far off still
  // sees the edge it should move to.
  int search_half_window = 15;

  // An edge is a local maximum of |dI/dn| (the Sobel derivative along the normal, share of full
  // scale per pixel) of at least this much: 0.03 is a step of 6 % of full scale (15 grey levels of
  // 255), well above the derivative noise of a sensor with 1 to 2 % noise (about 0.005 after
  // Sobel smoothing), and below the contrast of a limb against any background it can be seen on.
  Real edge_threshold = 0.03;

  // Isard and Blake's observation model: the edge of the true curve is found at a distance nu with
  // a Gaussian of this standard deviation. 2 px: the model's cones and the blur of the edge put
  // the contour's edge within a pixel or two of the projected curve.
  Real edge_sigma_px = 2.0;

  // alpha = q lambda of Isard and Blake: q, the probability that the true edge is not detected,
  // times lambda, the density of clutter edges along a normal. q = 0.1 and one clutter edge per
  // 20 px (lambda = 0.05 per px) give 0.005.
  Real clutter_alpha = 0.005;

  // Spread of the initial particles around the coarse initial pose: the tracker's initial
  // uncertainty (TrackerConfig::initial_sigma), a coarse pose being off by a few cm and degrees.
  Phi initial_sigma = (Phi() << 0.05, 0.05, 0.05, 0.2, 0.2, 0.2, 0.2, 0.008, 0.008).finished();

  // Diffusion per nominal frame interval (random walk): half of the motion in one frame at 25 fps
  // at the typical fast rates of kinematic_defaults::kRate (1 m/s, 3 rad/s: 4 cm, 0.12 rad), so
  // that the cloud covers the motion of a typical frame within two standard deviations; radii 1 mm
  // (the fitted radii drift slowly). Scaled by sqrt(dt / nominal_frame_interval).
  Phi diffusion_sigma = (Phi() << 0.02, 0.02, 0.02, 0.06, 0.06, 0.06, 0.06, 0.001, 0.001).finished();

  // Plausible radii (metres) of r1 (elbow) and r4 (wrist, half the hand's breadth): a child's
  // wrist to a large adult's forearm in clothing.
  Real min_radius = 0.015;
  Real max_radius = 0.09;

  Real nominal_frame_interval = 1.0 / 25.0;  // s, when timestamps are missing or not increasing
  Real max_interval_s = 0.5;                 // s, longer gaps diffuse as this long

  std::uint64_t seed = 1;
  int threads = 0;  // worker threads of the likelihood; <= 0: one per hardware thread
};

class ParticleFilterMethod : public TrackingMethod {
 public:
  explicit ParticleFilterMethod(const ParticleFilterParams& params);

  Status init(const Rig& rig, const PersonDimensions& person, const Phi& initial_pose,
              std::uint8_t camera_mask, std::string& error) override;
  Status step(std::uint64_t frame_index, std::uint64_t timestamp_ns, const ImageView images[],
              TrackOutput& out) override;
  const char* name() const override { return "pf"; }

  const ParticleFilterParams& params() const { return params_; }
  int particle_count() const { return static_cast<int>(particles_.size()); }
  const std::vector<Phi>& particles() const { return particles_; }
  const std::vector<Real>& weights() const { return weights_; }  // normalised, after step()
  // Likelihood evaluations (particle x camera curves) in the last step.
  long long last_evaluations() const { return last_evaluations_; }

  // Log-likelihood of one parameter vector under the gradients of the last step, and how many of
  // its sample points found an edge; public for tests.
  Real log_likelihood(const Phi& phi, int* edges_found) const;

 private:
  bool radii_plausible(const Phi& phi) const;
  void resample();
  void diffuse(Real dt);
  void estimate(TrackOutput& out) const;

  ParticleFilterParams params_;
  Rig rig_;
  PersonDimensions person_{0, 0};
  std::uint8_t camera_mask_ = 0;
  std::unique_ptr<reference::ThreadPool> pool_;
  std::mt19937_64 rng_;
  std::vector<Phi> particles_;
  std::vector<Phi> selected_;
  std::vector<Real> log_likelihood_;
  std::vector<unsigned char> plausible_;
  std::vector<Real> weights_;
  reference::GradientImage gradients_[capacity::kMaxCameras];
  bool camera_active_[capacity::kMaxCameras] = {};
  Real likelihood_gain_ = 0;  // 1 / (sqrt(2 pi) sigma alpha)
  bool first_frame_ = true;
  bool have_timestamp_ = false;
  std::uint64_t last_timestamp_ns_ = 0;
  long long last_evaluations_ = 0;
};

// The `pf` method of moccd-eval.
std::unique_ptr<TrackingMethod> make_particle_filter_method(const ParticleFilterParams& params);

}  // namespace moccd
