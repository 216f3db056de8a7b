#include "moccd/reference/active_contour_method.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "moccd/angles.hpp"
#include "moccd/reference/curve_points.hpp"

namespace moccd {

namespace {

constexpr int kMaxRows = capacity::kMaxCameras * capacity::kMaxSamplePoints;

// Continuity and curvature of one camera's samples (Williams and Shah, divided by the mean spacing).
void internal_terms(const Vec2* points, int count, Real* continuity, Real* curvature) {
  Real spacing = 0;
  for (int k = 0; k + 1 < count; ++k) spacing += (points[k + 1] - points[k]).norm();
  spacing /= (count - 1);
  *continuity = 0;
  *curvature = 0;
  if (!(spacing > 0)) return;
  for (int k = 0; k + 1 < count; ++k) {
    const Real r = (points[k + 1] - points[k]).norm() / spacing - 1;
    *continuity += r * r;
  }
  for (int k = 1; k + 1 < count; ++k) {
    *curvature += (points[k + 1] - 2 * points[k] + points[k - 1]).squaredNorm() / (spacing * spacing);
  }
}

}  // namespace

struct ActiveContourMethod::Linearisation {
  Row9 gradient;
  PhiCov hessian;
  Row9 normal_rows[kMaxRows];  // n_k^T J_k of every sample: how far phi moves it along its normal
  int rows = 0;
};

ActiveContourMethod::ActiveContourMethod(const ActiveContourParams& params) : params_(params) {}

Status ActiveContourMethod::init(const Rig& rig, const PersonDimensions& person, const Phi& initial_pose,
                                 std::uint8_t camera_mask, std::string& error) {
  const ActiveContourParams& p = params_;
  if (p.model_count < 1 || p.model_count > capacity::kMaxFilters || p.samples_per_camera < 3 ||
      p.samples_per_camera > capacity::kMaxSamplePoints || p.scale_count < 1 || p.scale_count > ActiveContourParams::kMaxScales ||
      !(p.continuity_weight >= 0) || !(p.curvature_weight >= 0) || p.max_iterations < 1 ||
      !(p.step_tolerance_px > 0) || !(p.max_step_px > 0) || !(p.curvature_floor > 0) || !(p.damping >= 0) ||
      p.max_backtracks < 0 || !(p.prediction_sigma.minCoeff() > 0) || !(p.initial_sigma.minCoeff() > 0) ||
      !p.prediction_sigma.allFinite() || !p.initial_sigma.allFinite() || !(p.nominal_frame_interval > 0)) {
    error = "ac: parameters out of range";
    return Status::kInvalidArgument;
  }
  if (rig.camera_count < 1 || rig.camera_count > capacity::kMaxCameras) {
    error = "ac: the rig needs 1 to 3 cameras";
    return Status::kInvalidArgument;
  }
  if (!initial_pose.allFinite()) {
    error = "ac: the initial pose must be finite";
    return Status::kInvalidArgument;
  }
  int enabled = 0;
  for (int c = 0; c < rig.camera_count; ++c) enabled += (camera_mask >> c) & 1u;
  if (enabled == 0) {
    error = "ac: camera_mask enables none of the rig's cameras";
    return Status::kInvalidArgument;
  }
  for (int i = 0; i < p.scale_count; ++i) {
    if (!(p.scales_px[i] > 0)) {
      error = "ac: smoothing scales must be positive";
      return Status::kInvalidArgument;
    }
  }
  Message message;
  const Status configured = contour_.configure(person, p.samples_per_camera, message);
  if (!ok(configured)) {
    error = std::string("ac: ") + message.c_str();
    return configured;
  }
  rig_ = rig;
  person_ = person;
  camera_mask_ = camera_mask;
  initial_cov_ = p.initial_sigma.cwiseProduct(p.initial_sigma).asDiagonal();
  last_estimate_ = initial_pose;
  wrap_phi_angles(last_estimate_);
  for (int i = 0; i < p.model_count; ++i) {
    const Status s = filters_[i].init(p.models[i], p.noise, last_estimate_, initial_cov_);
    if (!ok(s)) {
      error = std::string("ac: filter ") + motion_model_name(p.models[i]) + " refused the initial pose";
      return s;
    }
  }
  fresh_start_ = true;
  have_timestamp_ = false;
  return Status::kOk;
}

void ActiveContourMethod::set_images(const ImageView images[]) {
  for (int c = 0; c < rig_.camera_count; ++c) {
    camera_active_[c] = ((camera_mask_ >> c) & 1u) && images[c].valid();
    for (int i = 0; i < params_.scale_count && camera_active_[c]; ++i) {
      reference::smoothed_gradient_magnitude(images[c], params_.scales_px[i], scratch_, gradients_[i][c]);
      camera_active_[c] = !gradients_[i][c].empty();
    }
  }
}

Real ActiveContourMethod::energy(const Phi& phi, int scale, Real* edge, Real* internal, Real* separation, int* valid,
                                 std::uint8_t* cameras) const {
  Real edge_sum = 0, internal_sum = 0;
  int samples = 0, inside = 0;
  std::uint8_t formed = 0;
  reference::CurvePoints curve;
  for (int c = 0; c < rig_.camera_count; ++c) {
    if (!camera_active_[c]) continue;
    samples += params_.samples_per_camera;
    const Status s = reference::curve_points(phi, person_, rig_.cameras[c], params_.samples_per_camera, curve);
    if (!ok(s)) continue;  // a curve that cannot be formed sees no edge
    formed = static_cast<std::uint8_t>(formed | (1u << c));
    for (int k = 0; k < curve.count; ++k) {
      if (!rig_.cameras[c].in_image(curve.point[k])) continue;
      edge_sum -= gradients_[scale][c].magnitude_at(curve.point[k](0), curve.point[k](1));
      ++inside;
    }
    Real continuity, curvature;
    internal_terms(curve.point, curve.count, &continuity, &curvature);
    internal_sum += params_.continuity_weight * continuity + params_.curvature_weight * curvature;
  }
  const Real n = samples > 0 ? samples : 1;
  if (edge != nullptr) *edge = edge_sum / n;
  if (internal != nullptr) *internal = internal_sum / n;
  if (separation != nullptr) *separation = inside > 0 ? -edge_sum / inside : 0.0;
  if (valid != nullptr) *valid = inside;
  if (cameras != nullptr) *cameras = formed;
  return (edge_sum + internal_sum) / n;
}

bool ActiveContourMethod::linearise(const Phi& phi, int scale, Linearisation& lin) const {
  static thread_local CameraContour contour;  // 30 KiB: off the stack
  lin.gradient.setZero();
  lin.hessian.setZero();
  lin.rows = 0;
  int samples = 0;
  const Real w_cont = params_.continuity_weight, w_curv = params_.curvature_weight;
  for (int c = 0; c < rig_.camera_count; ++c) {
    if (!camera_active_[c]) continue;
    samples += params_.samples_per_camera;
    if (!ok(contour_.compute(phi, rig_.cameras[c], contour))) continue;
    const reference::GradientImage& g = gradients_[scale][c];
    const int count = contour.sample_count;
    for (int k = 0; k < count; ++k) {
      const ContourSample& s = contour.samples[k];
      const Row9 row = s.normal.transpose() * s.jacobian;
      lin.normal_rows[lin.rows++] = row;
      if (!s.valid) continue;
      // Central differences of G along the normal: slope and curvature of -G there.
      const Vec2 a = s.point - s.normal, b = s.point + s.normal;
      const Real g0 = g.magnitude_at(s.point(0), s.point(1));
      const Real ga = g.magnitude_at(a(0), a(1)), gb = g.magnitude_at(b(0), b(1));
      const Real slope = 0.5 * (gb - ga);
      const Real curvature = std::max(-(gb - 2 * g0 + ga), params_.curvature_floor);
      lin.gradient -= slope * row;
      lin.hessian += curvature * row.transpose() * row;
    }
    Real spacing = 0;
    for (int k = 0; k + 1 < count; ++k) spacing += (contour.samples[k + 1].point - contour.samples[k].point).norm();
    spacing /= (count - 1);
    if (!(spacing > 0)) continue;
    for (int k = 0; k + 1 < count; ++k) {
      const Vec2 d = contour.samples[k + 1].point - contour.samples[k].point;
      const Real length = d.norm();
      if (!(length > 0)) continue;
      const Real r = length / spacing - 1;
      const Row9 jr = (d / length).transpose() * (contour.samples[k + 1].jacobian - contour.samples[k].jacobian) / spacing;
      lin.gradient += 2 * w_cont * r * jr;
      lin.hessian += 2 * w_cont * jr.transpose() * jr;
    }
    for (int k = 1; k + 1 < count; ++k) {
      const Vec2 r = (contour.samples[k + 1].point - 2 * contour.samples[k].point + contour.samples[k - 1].point) / spacing;
      const Mat2x9 jr = (contour.samples[k + 1].jacobian - 2 * contour.samples[k].jacobian +
                         contour.samples[k - 1].jacobian) / spacing;
      lin.gradient += 2 * w_curv * r.transpose() * jr;
      lin.hessian += 2 * w_curv * jr.transpose() * jr;
    }
  }
  if (lin.rows == 0 || samples == 0) return false;
  lin.gradient /= samples;
  lin.hessian /= samples;
  return lin.gradient.allFinite() && lin.hessian.allFinite();
}

ActiveContourFit ActiveContourMethod::fit(const Phi& start) const {
  ActiveContourFit result = fit_at_scale(start, 0);
  int iterations = result.iterations;
  for (int i = 1; i < params_.scale_count; ++i) {
    result = fit_at_scale(result.phi, i);
    iterations += result.iterations;
  }
  result.iterations = iterations;
  return result;
}

ActiveContourFit ActiveContourMethod::fit_at_scale(const Phi& start, int scale) const {
  static thread_local Linearisation lin;
  ActiveContourFit result;
  Phi phi = start;
  std::uint8_t cameras = 0;
  Real e = energy(phi, scale, nullptr, nullptr, nullptr, nullptr, &cameras);
  int iterations = 0;
  bool converged = false;
  for (; iterations < params_.max_iterations; ++iterations) {
    if (!linearise(phi, scale, lin)) break;
    PhiCov a = lin.hessian;
    const Real ridge = 1e-9 * lin.hessian.trace() / kPhiDim + 1e-12;
    for (int i = 0; i < kPhiDim; ++i) a(i, i) += params_.damping * lin.hessian(i, i) + ridge;
    const Eigen::LDLT<PhiCov> factor(a);
    if (factor.info() != Eigen::Success) break;
    Phi delta = -factor.solve(lin.gradient.transpose());
    if (!delta.allFinite()) break;
    Real move = 0;
    for (int r = 0; r < lin.rows; ++r) move = std::max(move, std::abs(lin.normal_rows[r].dot(delta)));
    if (move > params_.max_step_px) {
      delta *= params_.max_step_px / move;
      move = params_.max_step_px;
    }
    bool accepted = false;
    Phi candidate;
    for (int b = 0; b <= params_.max_backtracks; ++b) {
      candidate = phi + delta;
      wrap_phi_angles(candidate);
      std::uint8_t formed = 0;
      const Real ec = energy(candidate, scale, nullptr, nullptr, nullptr, nullptr, &formed);
      // A candidate whose curve can no longer be formed in some camera would only lose that
      // camera's energy: not an improvement, whatever its number says.
      if (std::isfinite(ec) && ec < e && (formed & cameras) == cameras) {
        e = ec;
        accepted = true;
        break;
      }
      delta *= 0.5;
      move *= 0.5;
    }
    if (!accepted) {
      converged = true;  // no descent left at the resolution of the line search
      ++iterations;
      break;
    }
    phi = candidate;
    if (move < params_.step_tolerance_px) {
      converged = true;
      ++iterations;
      break;
    }
  }
  result.phi = phi;
  result.energy = energy(phi, scale, nullptr, nullptr, &result.separation, &result.valid_samples, &result.cameras_used);
  result.iterations = iterations;
  result.converged = converged;
  result.usable = phi.allFinite() && std::isfinite(result.energy) &&
                  result.valid_samples >= params_.min_valid_samples;
  return result;
}

Status ActiveContourMethod::step(std::uint64_t frame_index, std::uint64_t timestamp_ns, const ImageView images[],
                                 TrackOutput& out) {
  out = TrackOutput{};
  out.frame_index = frame_index;
  out.timestamp_ns = timestamp_ns;
  if (!filters_[0].initialised()) return Status::kInvalidArgument;  // not initialised
  for (int c = 0; c < rig_.camera_count; ++c) {
    if (images[c].valid()) out.camera_mask = static_cast<std::uint8_t>(out.camera_mask | (1u << c));
  }
  Real dt = params_.nominal_frame_interval;
  if (have_timestamp_ && timestamp_ns > last_timestamp_ns_) dt = static_cast<Real>(timestamp_ns - last_timestamp_ns_) * 1e-9;
  dt = std::min(dt, params_.noise.max_interval_s);
  have_timestamp_ = true;
  last_timestamp_ns_ = timestamp_ns;

  set_images(images);
  const int n = params_.model_count;
  WtaCandidate candidates[capacity::kMaxFilters];
  Real distances[capacity::kMaxFilters];
  for (int i = 0; i < n; ++i) {
    if (fresh_start_) {
      start_[i] = filters_[i].phi();
    } else {
      if (!ok(filters_[i].predict(dt))) filters_[i].reset(filters_[i].phi(), initial_cov_);
      start_[i] = filters_[i].predicted_phi();
    }
    fits_[i] = fit(start_[i]);
    distances[i] = phi_difference(fits_[i].phi, start_[i]).cwiseQuotient(params_.prediction_sigma).norm();
    candidates[i] = WtaCandidate{fits_[i].usable, -fits_[i].energy, distances[i], fits_[i].separation};
  }
  const WtaDecision decision = winner_takes_all(candidates, n, params_.wta);
  out.rule = decision.rule;
  out.winner = decision.winner;
  if (decision.winner < 0) {
    out.state = TrackState::kLost;
    out.pose_valid = false;
    fill_pose(start_[0], initial_cov_, person_, out);
    for (int i = 0; i < n; ++i) filters_[i].reset(last_estimate_, initial_cov_);
    fresh_start_ = true;
    return Status::kOk;
  }
  const ActiveContourFit& best = fits_[decision.winner];
  for (int i = 0; i < n; ++i) {
    if (!ok(filters_[i].update(best.phi))) filters_[i].reset(best.phi, initial_cov_);
  }
  fresh_start_ = false;
  last_estimate_ = best.phi;
  out.state = TrackState::kTracking;
  out.pose_valid = true;
  out.winner_model = params_.models[decision.winner];
  out.confirmation = -best.energy;
  out.separation = best.separation;
  out.prediction_distance = distances[decision.winner];
  out.iterations = best.iterations;
  out.converged = best.converged;
  out.cameras_used = best.cameras_used;
  fill_pose(best.phi, filters_[decision.winner].cov(), person_, out);
  return Status::kOk;
}

std::unique_ptr<TrackingMethod> make_active_contour_method(const ActiveContourParams& params) {
  return std::make_unique<ActiveContourMethod>(params);
}

}  // namespace moccd
