#include "moccd/reference/particle_filter_method.hpp"

#include <algorithm>
#include <cmath>

#include "moccd/angles.hpp"

namespace moccd {

namespace {

constexpr Real kMinLogWeight = -700;  // exp() of anything lower is 0 for a double (no underflow)

// Distance (pixels along the normal, signed) of the grey-value edge nearest to the curve point:
// the local maximum of |dI/dn| above the threshold with the smallest |offset|, refined to sub-pixel
// by a parabola through its neighbours. False when the window holds no edge.
bool nearest_edge(const reference::GradientImage& g, const Vec2& point, const Vec2& normal,
                  int half_window, Real threshold, Real* offset) {
  // |dI/dn| at t pixels along the normal (nearest pixel), computed on demand: most particles find
  // their edge within a few pixels, so the window is rarely read in full.
  constexpr int kMaxWindow = 2 * 64 + 3;
  float profile[kMaxWindow];
  bool known[kMaxWindow] = {};
  const int centre = half_window + 1;  // one extra on each side for the local-maximum test
  const float nx = static_cast<float>(normal(0)), ny = static_cast<float>(normal(1));
  auto at = [&](int i) {
    if (!known[i]) {
      const Real t = i - centre;
      const int x = static_cast<int>(std::floor(point(0) + t * normal(0) + 0.5));
      const int y = static_cast<int>(std::floor(point(1) + t * normal(1) + 0.5));
      profile[i] = g.inside(x, y) ? std::abs(g.gx[g.index(x, y)] * nx + g.gy[g.index(x, y)] * ny) : 0.0f;
      known[i] = true;
    }
    return profile[i];
  };
  const float level = static_cast<float>(threshold);
  for (int distance = 0; distance <= half_window; ++distance) {
    for (int sign = -1; sign <= 1; sign += 2) {
      if (distance == 0 && sign > 0) break;
      const int i = centre + sign * distance;
      const float v = at(i);
      if (v < level) continue;
      const float left = at(i - 1), right = at(i + 1);
      if (v >= left && v > right) {
        const Real curvature = static_cast<Real>(left) - 2 * static_cast<Real>(v) + static_cast<Real>(right);
        const Real shift = curvature < 0 ? 0.5 * (static_cast<Real>(left) - right) / curvature : 0.0;
        *offset = sign * distance + std::clamp(shift, -0.5, 0.5);
        return true;
      }
    }
  }
  return false;
}

}  // namespace

ParticleFilterMethod::ParticleFilterMethod(const ParticleFilterParams& params) : params_(params) {}

Status ParticleFilterMethod::init(const Rig& rig, const PersonDimensions& person, const Phi& initial_pose,
                                  std::uint8_t camera_mask, std::string& error) {
  const ParticleFilterParams& p = params_;
  if (p.particles < 1 || p.samples_per_camera < 2 || p.samples_per_camera > capacity::kMaxSamplePoints ||
      p.search_half_window < 1 || p.search_half_window > 64 || !(p.edge_threshold > 0) ||
      !(p.edge_sigma_px > 0) || !(p.clutter_alpha > 0) || !(p.initial_sigma.minCoeff() >= 0) ||
      !p.initial_sigma.allFinite() || !(p.diffusion_sigma.minCoeff() >= 0) || !p.diffusion_sigma.allFinite() ||
      !(p.min_radius > 0) || !(p.max_radius > p.min_radius) || !(p.nominal_frame_interval > 0) ||
      !(p.max_interval_s > 0)) {
    error = "pf: parameters out of range";
    return Status::kInvalidArgument;
  }
  if (rig.camera_count < 1 || rig.camera_count > capacity::kMaxCameras) {
    error = "pf: the rig needs 1 to 3 cameras";
    return Status::kInvalidArgument;
  }
  if (!initial_pose.allFinite() || !(person.forearm_length > 0) || !(person.hand_length > 0)) {
    error = "pf: the initial pose and the person's lengths must be finite and positive";
    return Status::kInvalidArgument;
  }
  int enabled = 0;
  for (int c = 0; c < rig.camera_count; ++c) enabled += (camera_mask >> c) & 1u;
  if (enabled == 0) {
    error = "pf: camera_mask enables none of the rig's cameras";
    return Status::kInvalidArgument;
  }
  rig_ = rig;
  person_ = person;
  camera_mask_ = camera_mask;
  if (!pool_) pool_ = std::make_unique<reference::ThreadPool>(p.threads);
  likelihood_gain_ = 1.0 / (std::sqrt(2 * kPi) * p.edge_sigma_px * p.clutter_alpha);
  rng_.seed(p.seed);
  const std::size_t n = static_cast<std::size_t>(p.particles);
  particles_.resize(n);
  selected_.resize(n);
  log_likelihood_.assign(n, 0);
  plausible_.assign(n, 1);
  weights_.assign(n, 1.0 / static_cast<Real>(n));
  std::normal_distribution<Real> normal(0, 1);
  for (Phi& particle : particles_) {
    for (int i = 0; i < kPhiDim; ++i) particle[i] = initial_pose[i] + p.initial_sigma[i] * normal(rng_);
    wrap_phi_angles(particle);
  }
  first_frame_ = true;
  have_timestamp_ = false;
  return Status::kOk;
}

bool ParticleFilterMethod::radii_plausible(const Phi& phi) const {
  return phi[kR1] >= params_.min_radius && phi[kR1] <= params_.max_radius && phi[kR4] >= params_.min_radius &&
         phi[kR4] <= params_.max_radius;
}

Real ParticleFilterMethod::log_likelihood(const Phi& phi, int* edges_found) const {
  const Real two_sigma2 = 2 * params_.edge_sigma_px * params_.edge_sigma_px;
  Real sum = 0;
  int found = 0;
  reference::CurvePoints curve;
  for (int c = 0; c < rig_.camera_count; ++c) {
    if (!camera_active_[c]) continue;
    // A camera in which the curve cannot be formed observes nothing: factor 1 at every point.
    if (!ok(reference::curve_points(phi, person_, rig_.cameras[c], params_.samples_per_camera, curve))) continue;
    for (int k = 0; k < curve.count; ++k) {
      Real offset;
      if (!nearest_edge(gradients_[c], curve.point[k], curve.normal[k], params_.search_half_window,
                        params_.edge_threshold, &offset)) {
        continue;
      }
      ++found;
      sum += std::log1p(likelihood_gain_ * std::exp(-offset * offset / two_sigma2));
    }
  }
  if (edges_found != nullptr) *edges_found = found;
  return sum;
}

void ParticleFilterMethod::resample() {
  // Systematic resampling: one uniform offset, N equally spaced pointers into the cumulative weights.
  const int n = particle_count();
  std::uniform_real_distribution<Real> uniform(0, 1.0 / n);
  Real pointer = uniform(rng_);
  Real cumulative = weights_[0];
  int source = 0;
  for (int i = 0; i < n; ++i) {
    while (pointer > cumulative && source + 1 < n) cumulative += weights_[static_cast<std::size_t>(++source)];
    selected_[static_cast<std::size_t>(i)] = particles_[static_cast<std::size_t>(source)];
    pointer += 1.0 / n;
  }
  particles_.swap(selected_);
}

void ParticleFilterMethod::diffuse(Real dt) {
  const Phi sigma = params_.diffusion_sigma * std::sqrt(dt / params_.nominal_frame_interval);
  std::normal_distribution<Real> normal(0, 1);
  for (Phi& particle : particles_) {
    for (int i = 0; i < kPhiDim; ++i) particle[i] += sigma[i] * normal(rng_);
    wrap_phi_angles(particle);
  }
}

Status ParticleFilterMethod::step(std::uint64_t frame_index, std::uint64_t timestamp_ns, const ImageView images[],
                                  TrackOutput& out) {
  out = TrackOutput{};
  out.frame_index = frame_index;
  out.timestamp_ns = timestamp_ns;
  if (particles_.empty()) return Status::kInvalidArgument;  // not initialised

  Real dt = params_.nominal_frame_interval;
  if (have_timestamp_ && timestamp_ns > last_timestamp_ns_) {
    dt = static_cast<Real>(timestamp_ns - last_timestamp_ns_) * 1e-9;
  }
  dt = std::min(dt, params_.max_interval_s);
  have_timestamp_ = true;
  last_timestamp_ns_ = timestamp_ns;

  if (!first_frame_) {
    resample();
    diffuse(dt);
  }
  first_frame_ = false;

  for (int c = 0; c < rig_.camera_count; ++c) {
    const bool delivered = images[c].valid();
    if (delivered) out.camera_mask = static_cast<std::uint8_t>(out.camera_mask | (1u << c));
    camera_active_[c] = delivered && ((camera_mask_ >> c) & 1u);
    if (camera_active_[c]) {
      reference::sobel_gradient(images[c], gradients_[c]);
      camera_active_[c] = !gradients_[c].empty();
    }
    if (camera_active_[c]) out.cameras_used = static_cast<std::uint8_t>(out.cameras_used | (1u << c));
  }

  pool_->run(particle_count(), [this](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      plausible_[k] = radii_plausible(particles_[k]);
      log_likelihood_[k] = plausible_[k] ? log_likelihood(particles_[k], nullptr) : 0;
    }
  });
  long long evaluations = 0;
  for (int c = 0; c < rig_.camera_count; ++c) evaluations += camera_active_[c] ? particle_count() : 0;
  last_evaluations_ = evaluations;

  // Normalised weights, relative to the best particle so that exp() cannot overflow.
  Real best = 0;
  bool any = false;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    if (plausible_[k] && (!any || log_likelihood_[k] > best)) best = log_likelihood_[k];
    any = any || plausible_[k];
  }
  Real total = 0;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const Real d = log_likelihood_[k] - best;
    weights_[k] = (!any || plausible_[k]) && d > kMinLogWeight ? std::exp(d) : 0.0;
    total += weights_[k];
  }
  for (Real& w : weights_) w /= total;  // total >= 1: the best particle has weight 1

  estimate(out);
  return Status::kOk;
}

void ParticleFilterMethod::estimate(TrackOutput& out) const {
  // Weighted mean; angles on the circle (the mean of unit vectors), radii and position linearly.
  Phi mean = Phi::Zero();
  Real sines[kPhiDim] = {}, cosines[kPhiDim] = {};
  Real sum_w2 = 0;
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const Real w = weights_[k];
    if (w == 0) continue;
    sum_w2 += w * w;
    for (int i = 0; i < kPhiDim; ++i) {
      if (is_angle_index(i)) {
        sines[i] += w * std::sin(particles_[k][i]);
        cosines[i] += w * std::cos(particles_[k][i]);
      } else {
        mean[i] += w * particles_[k][i];
      }
    }
  }
  for (int i = kAlpha1; i <= kBeta2; ++i) mean[i] = std::atan2(sines[i], cosines[i]);

  PhiCov cov = PhiCov::Zero();
  const LimbPoints mean_points = limb_points(mean, person_);
  Mat3 point_cov[3] = {Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};
  for (std::size_t k = 0; k < particles_.size(); ++k) {
    const Real w = weights_[k];
    if (w == 0) continue;
    const Phi d = phi_difference(particles_[k], mean);
    cov += w * d * d.transpose();
    const LimbPoints pts = limb_points(particles_[k], person_);
    const Vec3 d1 = pts.p1 - mean_points.p1, d2 = pts.p2 - mean_points.p2, d3 = pts.p3 - mean_points.p3;
    point_cov[0] += w * d1 * d1.transpose();
    point_cov[1] += w * d2 * d2.transpose();
    point_cov[2] += w * d3 * d3.transpose();
  }
  out.phi = mean;
  out.phi_cov = cov;
  out.points = mean_points;
  for (int p = 0; p < 3; ++p) out.point_cov[p] = point_cov[p];
  out.state = TrackState::kTracking;
  out.pose_valid = true;
  out.winner = -1;
  out.iterations = 1;
  out.converged = true;
  out.confirmation = sum_w2 > 0 ? 1.0 / sum_w2 / static_cast<Real>(particles_.size()) : 0.0;
  int found = 0;
  int points = 0;
  for (int c = 0; c < rig_.camera_count; ++c) points += camera_active_[c] ? params_.samples_per_camera : 0;
  log_likelihood(mean, &found);
  out.separation = points > 0 ? static_cast<Real>(found) / points : 0.0;
}

std::unique_ptr<TrackingMethod> make_particle_filter_method(const ParticleFilterParams& params) {
  return std::make_unique<ParticleFilterMethod>(params);
}

}  // namespace moccd
