#include "moccd/kinematic_filter.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace moccd {
namespace {

constexpr int kAngleIndices[] = {kAlpha1, kBeta1, kAlpha2, kBeta2};

// Largest asymmetry |A - A^T| accepted in a covariance, relative to its largest entry: rounding in
// whoever computed it leaves ~1e-15; anything near 1e-8 is not a covariance but a bug upstream.
constexpr Real kSymmetryTolerance = 1e-8;

template <int N>
using Vec = Eigen::Matrix<Real, N, 1>;
template <int N>
using Mat = Eigen::Matrix<Real, N, N>;

// Element-wise std::isfinite: Eigen's allFinite() computes x - x, which raises FE_INVALID on inf.
template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  for (int c = 0; c < m.cols(); ++c) {
    for (int r = 0; r < m.rows(); ++r) {
      if (!std::isfinite(m(r, c))) return false;
    }
  }
  return true;
}

bool positive_finite(Real v) { return std::isfinite(v) && v > 0; }
bool positive_finite(const PhiGroups& g) {
  return positive_finite(g.position) && positive_finite(g.angle) && positive_finite(g.radius);
}

// The angles live in the first block of the state (phi); their rates are not wrapped.
template <typename Derived>
void wrap_angles(Eigen::MatrixBase<Derived>& v) {
  for (int i : kAngleIndices) v(i) = wrap_angle(v(i));
}

template <int N>
Mat<N> symmetrised(const Mat<N>& m) {
  return Real(0.5) * (m + m.transpose());
}

// A covariance the filter may adopt: finite, positive diagonal, positive definite.
template <int N>
bool usable_covariance(const Mat<N>& p) {
  if (!all_finite(p)) return false;
  for (int i = 0; i < N; ++i) {
    if (!(p(i, i) > 0)) return false;
  }
  Eigen::LLT<Mat<N>> llt(p);
  return llt.info() == Eigen::Success;
}

// Symmetric within kSymmetryTolerance and positive definite: what a caller may pass as a covariance.
bool valid_input_covariance(const PhiCov& c) {
  if (!all_finite(c)) return false;
  const Real scale = c.cwiseAbs().maxCoeff();
  if (!(scale > 0)) return false;
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > kSymmetryTolerance * scale) return false;
  return usable_covariance<kPhiDim>(symmetrised<kPhiDim>(c));
}

constexpr Real factorial(int k) { return k <= 1 ? 1 : k * factorial(k - 1); }

// One parameter's transition over dt for a model of order K: F(a, b) = dt^(b-a) / (b-a)!.
template <int K>
Mat<K + 1> transition_1d(Real dt) {
  Mat<K + 1> f = Mat<K + 1>::Zero();
  for (int a = 0; a <= K; ++a) {
    for (int b = a; b <= K; ++b) f(a, b) = std::pow(dt, b - a) / factorial(b - a);
  }
  return f;
}

// One parameter's process noise over dt for unit spectral density of the white noise driving the
// K-th derivative: Q(a, b) = integral_0^dt F(a, K)(s) F(b, K)(s) ds
//   = dt^(2K+1-a-b) / ((2K+1-a-b) (K-a)! (K-b)!)
// which gives [dt] for CP, [dt^3/3 dt^2/2; dt^2/2 dt] for CV and the dt^5/20 ... matrix for CA
// (Bar-Shalom, Li, Kirubarajan 2001, Eq. 6.2.2-12 and 6.2.3-8).
template <int K>
Mat<K + 1> noise_1d(Real dt) {
  Mat<K + 1> q;
  for (int a = 0; a <= K; ++a) {
    for (int b = 0; b <= K; ++b) {
      const int power = 2 * K + 1 - a - b;
      q(a, b) = std::pow(dt, power) / (power * factorial(K - a) * factorial(K - b));
    }
  }
  return q;
}

template <int N>
Status predict_fixed(const Phi& psd, Real dt, KinematicState& x, KinematicCov& p) {
  constexpr int kOrder = N / kPhiDim - 1;
  const Mat<kOrder + 1> f1 = transition_1d<kOrder>(dt);
  const Mat<kOrder + 1> q1 = noise_1d<kOrder>(dt);
  // The parameters move independently: F = kron(F1, I9), Q = kron(Q1, diag(psd)).
  Mat<N> f = Mat<N>::Zero();
  Mat<N> q = Mat<N>::Zero();
  for (int a = 0; a <= kOrder; ++a) {
    for (int b = 0; b <= kOrder; ++b) {
      for (int i = 0; i < kPhiDim; ++i) {
        f(a * kPhiDim + i, b * kPhiDim + i) = f1(a, b);
        q(a * kPhiDim + i, b * kPhiDim + i) = q1(a, b) * psd(i);
      }
    }
  }
  Vec<N> x_new = f * x.head<N>();
  wrap_angles(x_new);
  const Mat<N> p_new = symmetrised<N>(f * p.topLeftCorner<N, N>() * f.transpose() + q);
  if (!all_finite(x_new) || !usable_covariance<N>(p_new)) return Status::kDegenerate;
  x.head<N>() = x_new;
  p.topLeftCorner<N, N>() = p_new;
  return Status::kOk;
}

// Innovation: the measurement minus the state's phi, with the angles' difference wrapped.
Phi innovation(const Phi& measured, const Phi& state_phi) {
  Phi y = measured - state_phi;
  wrap_angles(y);
  return y;
}

template <int N>
Status update_fixed(const Phi& measured, const PhiCov& r, KinematicState& x, KinematicCov& p,
                    Real* nis) {
  const Vec<N> x_prior = x.head<N>();
  const Mat<N> p_prior = p.topLeftCorner<N, N>();
  const Phi y = innovation(measured, x_prior.template head<kPhiDim>());
  // H = [I 0 0]: H P H^T is the phi block and P H^T the first nine columns.
  const PhiCov s = symmetrised<kPhiDim>(p_prior.template topLeftCorner<kPhiDim, kPhiDim>() + r);
  const Eigen::LLT<PhiCov> llt(s);
  if (llt.info() != Eigen::Success) return Status::kDegenerate;
  // K = P H^T S^-1 from S K^T = H P (S is symmetric): a solve against the factor, no inverse.
  const Eigen::Matrix<Real, kPhiDim, N> hp = p_prior.template topRows<kPhiDim>();
  const Eigen::Matrix<Real, N, kPhiDim> k = llt.solve(hp).transpose();
  Vec<N> x_new = x_prior + k * y;
  wrap_angles(x_new);
  // Joseph form (I - K H) P (I - K H)^T + K R K^T: positive semi-definite by construction, also
  // for a gain that rounding has moved off the optimum.
  Mat<N> i_kh = Mat<N>::Identity();
  i_kh.template leftCols<kPhiDim>() -= k;
  const Mat<N> p_new =
      symmetrised<N>(i_kh * p_prior * i_kh.transpose() + k * r * k.transpose());
  const Real nis_new = y.dot(llt.solve(y));
  if (!all_finite(x_new) || !std::isfinite(nis_new) || !usable_covariance<N>(p_new)) {
    return Status::kDegenerate;
  }
  x.head<N>() = x_new;
  p.topLeftCorner<N, N>() = p_new;
  *nis = nis_new;
  return Status::kOk;
}

}  // namespace

const char* motion_model_name(MotionModel m) {
  switch (m) {
    case MotionModel::kConstantPosition: return "cp";
    case MotionModel::kConstantVelocity: return "cv";
    case MotionModel::kConstantAcceleration: return "ca";
  }
  return "unknown";
}

int motion_model_order(MotionModel m) {
  switch (m) {
    case MotionModel::kConstantPosition: return 0;
    case MotionModel::kConstantVelocity: return 1;
    case MotionModel::kConstantAcceleration: return 2;
  }
  return 0;
}

int motion_model_state_dim(MotionModel m) { return kPhiDim * (motion_model_order(m) + 1); }

Phi per_parameter(const PhiGroups& groups) {
  Phi v;
  v << groups.position, groups.position, groups.position, groups.angle, groups.angle, groups.angle,
      groups.angle, groups.radius, groups.radius;
  return v;
}

Status validate_kinematic_noise(const KinematicNoise& noise) {
  const bool positive = positive_finite(noise.cp_velocity_psd) &&
                        positive_finite(noise.cv_acceleration_psd) &&
                        positive_finite(noise.ca_jerk_psd) &&
                        positive_finite(noise.measurement_sigma) &&
                        positive_finite(noise.moccd_floor_sigma) &&
                        positive_finite(noise.moccd_ceiling_sigma) &&
                        positive_finite(noise.initial_velocity_sigma) &&
                        positive_finite(noise.initial_acceleration_sigma) &&
                        positive_finite(noise.max_interval_s);
  if (!positive) return Status::kInvalidArgument;
  const PhiGroups& lo = noise.moccd_floor_sigma;
  const PhiGroups& hi = noise.moccd_ceiling_sigma;
  if (!(lo.position < hi.position && lo.angle < hi.angle && lo.radius < hi.radius)) {
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status KinematicFilter::init(MotionModel model, const KinematicNoise& noise, const Phi& initial_phi,
                             const PhiCov& initial_cov) {
  if (model != MotionModel::kConstantPosition && model != MotionModel::kConstantVelocity &&
      model != MotionModel::kConstantAcceleration) {
    return Status::kInvalidArgument;
  }
  const Status noise_status = validate_kinematic_noise(noise);
  if (!ok(noise_status)) return noise_status;
  if (!all_finite(initial_phi) || !valid_input_covariance(initial_cov)) {
    return Status::kInvalidArgument;
  }
  model_ = model;
  noise_ = noise;
  initialised_ = true;
  return reset(initial_phi, initial_cov);
}

Status KinematicFilter::reset(const Phi& phi, const PhiCov& cov) {
  if (!initialised_) return Status::kInvalidArgument;
  if (!all_finite(phi) || !valid_input_covariance(cov)) return Status::kInvalidArgument;
  x_.setZero();
  p_.setZero();
  x_.head<kPhiDim>() = phi;
  wrap_angles(x_);
  p_.topLeftCorner<kPhiDim, kPhiDim>() = symmetrised<kPhiDim>(cov);
  const int order = motion_model_order(model_);
  const Phi velocity_var = per_parameter(noise_.initial_velocity_sigma).array().square();
  const Phi acceleration_var = per_parameter(noise_.initial_acceleration_sigma).array().square();
  if (order >= 1) p_.block<kPhiDim, kPhiDim>(kPhiDim, kPhiDim) = velocity_var.asDiagonal();
  if (order >= 2) p_.block<kPhiDim, kPhiDim>(2 * kPhiDim, 2 * kPhiDim) = acceleration_var.asDiagonal();
  predicted_x_ = x_;
  posterior_x_ = x_;
  predicted_cov_ = p_.topLeftCorner<kPhiDim, kPhiDim>();
  posterior_cov_ = predicted_cov_;
  last_nis_ = 0;
  return Status::kOk;
}

Status KinematicFilter::predict(Real dt_s) {
  if (!initialised_) return Status::kInvalidArgument;
  if (!std::isfinite(dt_s) || !(dt_s > 0) || dt_s > noise_.max_interval_s) {
    return Status::kInvalidArgument;
  }
  Status status = Status::kOk;
  switch (model_) {
    case MotionModel::kConstantPosition:
      status = predict_fixed<kPhiDim>(per_parameter(noise_.cp_velocity_psd), dt_s, x_, p_);
      break;
    case MotionModel::kConstantVelocity:
      status = predict_fixed<2 * kPhiDim>(per_parameter(noise_.cv_acceleration_psd), dt_s, x_, p_);
      break;
    case MotionModel::kConstantAcceleration:
      status = predict_fixed<3 * kPhiDim>(per_parameter(noise_.ca_jerk_psd), dt_s, x_, p_);
      break;
  }
  if (!ok(status)) return status;
  predicted_x_ = x_;
  predicted_cov_ = p_.topLeftCorner<kPhiDim, kPhiDim>();
  return Status::kOk;
}

Status KinematicFilter::condition_measurement_cov(const PhiCov& moccd_cov, PhiCov* r) const {
  if (!valid_input_covariance(moccd_cov)) return Status::kInvalidArgument;
  const PhiCov s = symmetrised<kPhiDim>(moccd_cov);
  const Phi floor_var = per_parameter(noise_.moccd_floor_sigma).array().square();
  const Phi ceiling_var = per_parameter(noise_.moccd_ceiling_sigma).array().square();
  // Scale so that each variance plus its floor stays within the ceiling; a congruence with a
  // positive diagonal keeps S positive definite and its correlations unchanged.
  Phi d;
  for (int i = 0; i < kPhiDim; ++i) {
    const Real room = ceiling_var(i) - floor_var(i);
    d(i) = s(i, i) > room ? std::sqrt(room / s(i, i)) : Real(1);
  }
  *r = d.asDiagonal() * s * d.asDiagonal();
  r->diagonal() += floor_var;
  return Status::kOk;
}

Status KinematicFilter::update(const Phi& measured, const PhiCov& measurement_cov) {
  if (!initialised_) return Status::kInvalidArgument;
  if (!all_finite(measured)) return Status::kInvalidArgument;
  PhiCov r;
  const Status status = condition_measurement_cov(measurement_cov, &r);
  if (!ok(status)) return status;
  return update_with_r(measured, r);
}

Status KinematicFilter::update(const Phi& measured) {
  if (!initialised_) return Status::kInvalidArgument;
  if (!all_finite(measured)) return Status::kInvalidArgument;
  const PhiCov r = per_parameter(noise_.measurement_sigma).array().square().matrix().asDiagonal();
  return update_with_r(measured, r);
}

Status KinematicFilter::update_with_r(const Phi& measured, const PhiCov& r) {
  Status status = Status::kOk;
  switch (model_) {
    case MotionModel::kConstantPosition:
      status = update_fixed<kPhiDim>(measured, r, x_, p_, &last_nis_);
      break;
    case MotionModel::kConstantVelocity:
      status = update_fixed<2 * kPhiDim>(measured, r, x_, p_, &last_nis_);
      break;
    case MotionModel::kConstantAcceleration:
      status = update_fixed<3 * kPhiDim>(measured, r, x_, p_, &last_nis_);
      break;
  }
  if (!ok(status)) return status;
  posterior_x_ = x_;
  posterior_cov_ = p_.topLeftCorner<kPhiDim, kPhiDim>();
  return Status::kOk;
}

Phi KinematicFilter::predicted_phi() const { return predicted_x_.head<kPhiDim>(); }
PhiCov KinematicFilter::predicted_cov() const { return predicted_cov_; }
Phi KinematicFilter::phi() const { return posterior_x_.head<kPhiDim>(); }
PhiCov KinematicFilter::cov() const { return posterior_cov_; }

Phi KinematicFilter::velocity() const {
  if (motion_model_order(model_) < 1) return Phi::Zero();
  return posterior_x_.segment<kPhiDim>(kPhiDim);
}

Phi KinematicFilter::acceleration() const {
  if (motion_model_order(model_) < 2) return Phi::Zero();
  return posterior_x_.segment<kPhiDim>(2 * kPhiDim);
}

Status KinematicFilter::prediction_distance(const Phi& measured, Real* distance) const {
  if (!initialised_ || distance == nullptr) return Status::kInvalidArgument;
  if (!all_finite(measured)) return Status::kInvalidArgument;
  const Phi e = innovation(measured, predicted_x_.head<kPhiDim>());
  const Eigen::LLT<PhiCov> llt(predicted_cov_);
  if (llt.info() != Eigen::Success) return Status::kDegenerate;
  // e^T P^-1 e = |L^-1 e|^2 with P = L L^T.
  const Phi whitened = llt.matrixL().solve(e);
  const Real d = whitened.norm();
  if (!std::isfinite(d)) return Status::kDegenerate;
  *distance = d;
  return Status::kOk;
}

}  // namespace moccd
