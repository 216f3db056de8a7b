#include "moccd/moccd.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "moccd/angles.hpp"
#include "moccd/gaussian_table.hpp"
#include "moccd/pixel_sums.hpp"
#include "moccd/quadratic_form.hpp"

namespace moccd {

namespace {
const GaussianTable g_gaussian_table;
}  // namespace

const GaussianTable& gaussian_table() { return g_gaussian_table; }

namespace {


// Profile values that carry no grey value.
constexpr float kOutsideImage = -1.0f;
constexpr float kSaturatedPixel = -2.0f;

// Bilinear grey value, normalised, from the four pixels around a point and the point's fractions
// (fx, fy) beyond the first of them, in the arithmetic T.
template <typename T>
inline float bilinear(int p00, int p01, int p10, int p11, T fx, T fy, T inv_max) {
  const T top = p00 + fx * static_cast<T>(p01 - p00);
  const T bottom = p10 + fx * static_cast<T>(p11 - p10);
  return static_cast<float>((top + fy * (bottom - top)) * inv_max);
}

// Bilinear grey value at (x, y), normalised to 0..1; false outside the image. On the last row or
// column a point is on the far edge of the cell before it.
bool sample_bilinear(const ImageView& image, Real x, Real y, Real inv_max, float* out) {
  if (!(x >= 0) || !(y >= 0) || x > image.width - 1 || y > image.height - 1) return false;
  const int x0 = std::min(static_cast<int>(x), image.width - 2);
  const int y0 = std::min(static_cast<int>(y), image.height - 2);
  const std::uint16_t* row0 = image.pixels + static_cast<std::size_t>(y0) * image.stride + x0;
  const std::uint16_t* row1 = row0 + image.stride;
  *out = bilinear<Real>(row0[0], row0[1], row1[0], row1[1], x - x0, y - y0, inv_max);
  return true;
}

// Samples count pixels of a normal through (px, py) along (nx, ny), at distances along[first + i],
// every one of which lies where bilinear() reads inside the image ([0, width - 1) x
// [0, height - 1), and the image small enough for int offsets): out[i] is the normalised grey
// value, kSaturatedPixel where it is at or above saturation. Returns the number clipped. Three
// passes, so that the compiler vectorises the first and the last (SSE2, NEON) while every pixel
// gets the operations of bilinear() in its order: positions, the four pixels around each (a
// gather, which stays scalar: two loads of two pixels), the interpolation.
int sample_inside(const ImageView& image, Real px, Real py, Real nx, Real ny, const Real* along,
                  int first, int count, PixelReal inv_max, float saturation, float* out) {
  constexpr int kMax = capacity::kMaxPixelsPerNormal;
  const int stride = image.stride;
  std::int32_t offset_of[kMax];
  PixelReal fx[kMax], fy[kMax];
  for (int i = 0; i < count; ++i) {
    const Real x = px + along[first + i] * nx;
    const Real y = py + along[first + i] * ny;
    const int x0 = static_cast<int>(x);
    const int y0 = static_cast<int>(y);
    fx[i] = static_cast<PixelReal>(x - x0);
    fy[i] = static_cast<PixelReal>(y - y0);
    offset_of[i] = y0 * stride + x0;
  }
  // The two pixels of each row of the cell are neighbours in memory: one 32-bit load a row, the
  // first pixel in its low half (little-endian targets).
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "pixel pairs are read little-endian");
  std::uint32_t top[kMax], bottom[kMax];
  for (int i = 0; i < count; ++i) {
    const std::uint16_t* p = image.pixels + offset_of[i];
    std::memcpy(&top[i], p, sizeof(std::uint32_t));
    std::memcpy(&bottom[i], p + stride, sizeof(std::uint32_t));
  }
  int clipped = 0;
  for (int i = 0; i < count; ++i) {
    const int p00 = static_cast<int>(top[i] & 0xffffu), p01 = static_cast<int>(top[i] >> 16);
    const int p10 = static_cast<int>(bottom[i] & 0xffffu), p11 = static_cast<int>(bottom[i] >> 16);
    const float value = bilinear<PixelReal>(p00, p01, p10, p11, fx[i], fy[i], inv_max);
    const bool at_limit = value >= saturation;
    clipped += at_limit ? 1 : 0;
    out[i] = at_limit ? kSaturatedPixel : value;
  }
  return clipped;
}

// True when (x, y) lies where sample_inside may read: [0, width - 1) x [0, height - 1).
inline bool inside_for_bilinear(const ImageView& image, Real x, Real y) {
  return x >= 0 && y >= 0 && x < image.width - 1 && y < image.height - 1;
}

// Hanek's confident-side weight: zero unless the fuzzy assignment exceeds gamma1.
inline Real side_weight(Real assignment, Real gamma1, Real one_minus_gamma1) {
  if (assignment <= gamma1) return 0;
  const Real x = (assignment - gamma1) / one_minus_gamma1;
  const Real x2 = x * x;
  return x2 * x2 * x2;
}

bool all_finite(const PhiCov& m) { return m.allFinite(); }

}  // namespace

const char* fit_failure_name(FitFailure failure) {
  switch (failure) {
    case FitFailure::kNone: return "none";
    case FitFailure::kNoCameras: return "no cameras";
    case FitFailure::kContourOutside: return "contour outside the images";
    case FitFailure::kDegenerateGeometry: return "degenerate geometry";
    case FitFailure::kDegenerateHessian: return "degenerate Hessian";
    case FitFailure::kNoImageInformation: return "no image information";
    case FitFailure::kSaturated: return "saturated";
    case FitFailure::kNonFinite: return "non-finite value";
    case FitFailure::kBadPrior: return "prior covariance not positive definite";
  }
  return "unknown";
}

Status Moccd::configure(const MoccdParams& params, const PersonDimensions& person,
                        Message& error) {
  const int window = 2 * params.max_half_window + 1;
  if (params.samples_per_camera < 4 || params.samples_per_camera > capacity::kMaxSamplePoints) {
    error.set("moccd: samples_per_camera %d outside 4..%d", params.samples_per_camera,
              capacity::kMaxSamplePoints);
    return Status::kInvalidArgument;
  }
  if (params.min_half_window < 1 || params.max_half_window < params.min_half_window ||
      window > capacity::kMaxPixelsPerNormal) {
    error.set("moccd: half window %d..%d px does not fit 1..%d", params.min_half_window,
              params.max_half_window, (capacity::kMaxPixelsPerNormal - 1) / 2);
    return Status::kInvalidArgument;
  }
  if (!(params.pixel_step > 0) || !(params.min_sigma_px > 0) ||
      !(params.max_sigma_px >= params.min_sigma_px) || !(params.gamma1 >= 0 && params.gamma1 < 1) ||
      !(params.gamma2 > 0) || !(params.gamma3 > 0) || !(params.gamma4 >= 0) ||
      !(params.variance_floor > 0) || !(params.contraction >= 0 && params.contraction < 1) ||
      params.max_iterations < 1 || params.min_iterations < 1 || !(params.step_tolerance > 0) ||
      !(params.max_step_mahalanobis > 0) || !(params.smoothing_samples >= 0) ||
      !(params.min_radius > 0 && params.max_radius > params.min_radius) ||
      !(params.robust_tukey_c >= 0) || !(params.robust_min_scale_px > 0) ||
      !(params.inner_reach_of_width >= 0) || !(params.min_inner_reach_px >= 0) ||
      !(params.max_wrist_bend >= 0 && params.max_wrist_bend <= kPi) ||
      !(params.sigma_quantum >= 0 && params.sigma_quantum <= 0.5)) {
    error.set("moccd: a parameter is out of its range (see moccd_params.hpp)");
    return Status::kInvalidArgument;
  }
  params_ = params;
  person_ = person;
  window_reach_ = std::sqrt(2 * params.gamma2);
  distance_cut_ = std::exp(-params.gamma2);
  log_sigma_step_ = params.sigma_quantum > 0 ? std::log1p(params.sigma_quantum) : 0;
  for (int j = -kMaxHalfWindow; j <= kMaxHalfWindow; ++j) {
    pixel_offset_[kMaxHalfWindow + j] = j * params.pixel_step;
  }
  const Real scale = params.smoothing_samples;
  smoothing_reach_ = std::min(capacity::kMaxSamplePoints - 1,
                              scale > 0 ? static_cast<int>(std::ceil(3 * scale)) : 0);
  for (int i = 0; i <= smoothing_reach_; ++i) {
    const Real w = scale > 0 ? std::exp(-i / scale) : 1;
    smoothing_kernel_[smoothing_reach_ + i] = smoothing_kernel_[smoothing_reach_ - i] = w;
  }
  compute_window_weights(params.min_sigma_px, half_window_of(params.min_sigma_px),
                         window_weights_[0]);
  compute_window_weights(params.max_sigma_px, half_window_of(params.max_sigma_px),
                         window_weights_[1]);
  return limb_.configure(person, params.samples_per_camera, params.hand_outline, error);
}

// Samples the grey values along every normal of one camera's contour, with a window that follows
// the curve's current uncertainty along that normal.
bool Moccd::sample_normals(int camera, const ImageView& image, const PhiCov& cov,
                           int* saturated, int* sampled) {
  const CameraContour& contour = contours_[camera];
  const Real inv_max = 1.0 / std::max<Real>(1, image.max_value);
  const PixelReal pixel_inv_max = static_cast<PixelReal>(inv_max);
  const float saturation = static_cast<float>(params_.saturation_level);
  const bool int_offsets = static_cast<long long>(image.stride) * image.height <=
                           std::numeric_limits<std::int32_t>::max();
  int saturated_here = 0;
  for (int k = 0; k < contour.sample_count; ++k) {
    const ContourSample& s = contour.samples[k];
    half_window_[camera][k] = 0;
    if (!s.valid) continue;
    const Row9 row = s.normal.transpose() * s.jacobian;
    const Real variance = quadratic_form(row, cov);
    if (!std::isfinite(variance)) return false;
    const Real sigma = quantised_sigma(
        std::clamp(std::sqrt(std::max<Real>(0, variance)), params_.min_sigma_px, params_.max_sigma_px));
    const int h = half_window_of(sigma);
    sigma_[camera][k] = sigma;
    half_window_[camera][k] = h;
    float* profile = profile_[camera][k];
    // Inside, the limb is only as wide as the model says: pixels beyond its far edge are the
    // background on the other side and belong to neither side of this edge.
    const Real inner_reach = params_.inner_reach_of_width > 0
                                 ? std::max(params_.min_inner_reach_px,
                                            params_.inner_reach_of_width * s.width_px)
                                 : std::numeric_limits<Real>::infinity();
    const Real step = params_.pixel_step;
    const Real px = s.point.x(), py = s.point.y();
    const Real nx = s.normal.x(), ny = s.normal.y();
    int j = -h;
    for (; j <= h && j * step < -inner_reach; ++j) profile[j + h] = kOutsideImage;
    *sampled += 2 * h + 1;
    if (j > h) continue;
    // The pixel positions are monotone in j (so are their rounded values): when both ends of the
    // rest of the normal lie inside, every pixel between does, and the loop needs no checks.
    const Real first = j * step, last = h * step;
    if (int_offsets && inside_for_bilinear(image, px + first * nx, py + first * ny) &&
        inside_for_bilinear(image, px + last * nx, py + last * ny)) {
      saturated_here += sample_inside(image, px, py, nx, ny, pixel_offset_ + kMaxHalfWindow, j,
                                      h - j + 1, pixel_inv_max, saturation, profile + j + h);
    } else {
      for (; j <= h; ++j) {
        const Real offset = j * step;
        float value;
        if (!sample_bilinear(image, px + offset * nx, py + offset * ny, inv_max, &value)) {
          value = kOutsideImage;
        } else if (value >= saturation) {
          value = kSaturatedPixel;
          ++saturated_here;
        }
        profile[j + h] = value;
      }
    }
  }
  *saturated += saturated_here;
  return true;
}

// sigma on the grid min_sigma_px (1 + sigma_quantum)^i (nearest in log), within the clamp range;
// sigma itself when sigma_quantum is 0.
Real Moccd::quantised_sigma(Real sigma) const {
  if (log_sigma_step_ == 0) return sigma;
  const Real steps = std::round(std::log(sigma / params_.min_sigma_px) / log_sigma_step_);
  return std::min(params_.max_sigma_px, params_.min_sigma_px * std::exp(steps * log_sigma_step_));
}

// Window half-length (pixels) for an uncertainty sigma along the normal: where Hanek's distance
// weight reaches zero, sqrt(2 gamma2) sigma_hat, within the configured range.
int Moccd::half_window_of(Real sigma) const {
  const Real sigma_hat = params_.gamma3 * sigma + params_.gamma4;
  return std::clamp(static_cast<int>(std::ceil(window_reach_ * sigma_hat / params_.pixel_step)),
                    params_.min_half_window, params_.max_half_window);
}

// The per-pixel weights of a window with uncertainty sigma: Hanek's fuzzy assignment and the
// distance weighting, which tell how much each pixel counts in each side's statistics.
void Moccd::compute_window_weights(Real sigma, int h, WindowWeights& out) const {
  const GaussianTable& table = gaussian_table();
  const Real cut = distance_cut_;  // computed once in configure(), not for every window
  const Real gamma1 = params_.gamma1;
  // The table's assignment is below 1/2 for d < 0, exactly 1/2 at d = 0 and above 1/2 for d > 0:
  // with gamma1 >= 1/2 (the default) a pixel weighs on the side it lies on only, and the pixel at
  // d = 0 on neither.
  const bool two_sided = gamma1 < 0.5;
  out.sigma = sigma;
  out.h = h;
  const Real sigma_hat = params_.gamma3 * sigma + params_.gamma4;
  const Real inv_sigma = 1.0 / sigma;
  const Real inv_sigma_hat = 1.0 / sigma_hat;
  PixelReal* assignment = out.assignment + kMaxHalfWindow;
  PixelReal* density = out.density + kMaxHalfWindow;
  PixelReal* w_out = out.w_out + kMaxHalfWindow;
  PixelReal* w_in = out.w_in + kMaxHalfWindow;
  // The parameters in locals: the stores below could alias params_ for the compiler, which would
  // then load them again for every pixel.
  const Real step = params_.pixel_step;
  const Real* offset = pixel_offset_ + kMaxHalfWindow;  // d = offset[j] = j step
  const Real one_minus_gamma1 = 1 - gamma1;
  // u = d / sigma (d = j step, as below) grows with j and is odd in j (d and the product round the
  // same for -j as for j), so the pixels inside the table's range, -kRange < u < kRange, are
  // j = -inside..inside; a first guess from the real quotient, moved to that exact boundary.
  constexpr Real kRange = GaussianTable::kRange;
  const auto u_inside = [&](int j) { return (j * step) * inv_sigma < kRange; };
  int inside = static_cast<int>(std::min<Real>(h, kRange * sigma / step));
  while (inside < h && u_inside(inside + 1)) ++inside;
  while (inside > 0 && !u_inside(inside)) --inside;
  // Likewise |d / sigma_hat| is largest at j = +-h: when that is inside the range, so are all,
  // and the loops below are those of weigh_window(std::false_type) without any check.
  const bool bell_in_range = (h * step) * inv_sigma_hat < kRange;
  const auto weigh_window = [&](auto bell_checked) {
    // The distance weight of a pixel at d, 0 or below where it does not count.
    const auto distance_weight = [&](Real d) {
      const Real u = d * inv_sigma_hat;
      return (bell_checked ? table.bell(u) : table.bell_in_range(u)) - cut;
    };
    // Pixel j inside the table's range; outer and inner say whether it may count for that side
    // at all, which is known per half of the window, so the loops below test it once rather than
    // for every pixel.
    const auto weigh = [&](int j, bool outer, bool inner) {
      const Real d = offset[j];
      Real a, a_density;
      table.lookup_in_range(d * inv_sigma, &a, &a_density);
      assignment[j] = static_cast<PixelReal>(a);
      density[j] = static_cast<PixelReal>(a_density);
      const Real weight = distance_weight(d);
      const bool counts = weight > 0;
      w_out[j] = outer && counts
                     ? static_cast<PixelReal>(side_weight(a, gamma1, one_minus_gamma1) * weight)
                     : 0;
      w_in[j] = inner && counts
                    ? static_cast<PixelReal>(side_weight(1 - a, gamma1, one_minus_gamma1) * weight)
                    : 0;
    };
    // Pixel j beyond the table's range, on the side `a` says (0 inner, 1 outer): density 0, and
    // side_weight is exactly 1 on that side ((1 - gamma1) / (1 - gamma1), with gamma1 < 1) and 0
    // on the other (0 <= gamma1), so the side's weight is the distance weight times 1.
    const auto weigh_tail = [&](int j, Real a, PixelReal* w_side, PixelReal* w_other) {
      assignment[j] = static_cast<PixelReal>(a);
      density[j] = 0;
      const Real weight = distance_weight(offset[j]);
      w_side[j] = weight > 0 ? static_cast<PixelReal>(weight) : 0;
      w_other[j] = 0;
    };
    for (int j = -h; j < -inside; ++j) weigh_tail(j, 0, w_in, w_out);
    if (two_sided) {
      for (int j = -inside; j <= inside; ++j) weigh(j, true, true);
    } else {
      for (int j = -inside; j < 0; ++j) weigh(j, false, true);
      weigh(0, false, false);
      for (int j = 1; j <= inside; ++j) weigh(j, true, false);
    }
    for (int j = inside + 1; j <= h; ++j) weigh_tail(j, 1, w_out, w_in);
  };
  if (bell_in_range) {
    weigh_window(std::false_type{});
  } else {
    weigh_window(std::true_type{});
  }
  // Where the density is 0 a pixel adds exactly 0 to the normal sums, so accumulate leaves such
  // pixels at the ends of the window out unless it wants the cost. Inside the range the density
  // is never 0 (the table's smallest, at |u| = kRange, is about 5e-15).
  out.first_slope = -inside;
  out.last_slope = inside;
}

// Hanek's local statistics: for each sample point, weighted moments of the pixels confidently on
// each side, smoothed along the curve, give a mean and a variance per side.
void Moccd::local_statistics(int camera) {
  const CameraContour& contour = contours_[camera];
  const int n = contour.sample_count;
  const bool two_sided = params_.gamma1 < 0.5;  // see compute_window_weights
  int next_entry = kFixedWindowWeights;
  int last_entry = 0;
  for (int k = 0; k < n; ++k) {
    MomentSums& moments = moments_[k];
    moments.setZero();
    weights_of_[k] = 0;
    const int h = half_window_[camera][k];
    if (h == 0) continue;
    const Real sigma = sigma_[camera][k];
    int entry;
    if (sigma == window_weights_[0].sigma) {
      entry = 0;
    } else if (sigma == window_weights_[1].sigma) {
      entry = 1;
    } else if (sigma == window_weights_[last_entry].sigma) {
      entry = last_entry;
    } else {
      entry = next_entry++;
      compute_window_weights(sigma, h, window_weights_[entry]);
    }
    last_entry = entry;
    weights_of_[k] = entry;
    const WindowWeights& weights = window_weights_[entry];
    const PixelReal* w_out = weights.w_out + kMaxHalfWindow;
    const PixelReal* w_in = weights.w_in + kMaxHalfWindow;
    const float* centre = profile_[camera][k] + h;  // centre[j], j = -h..h
    SideMoments outer, inner;
    if (!two_sided) {
      one_sided_moments(centre, w_in, w_out, h, inner, outer);
    } else {
      for (int j = -h; j <= h; ++j) {
        const PixelReal v = centre[j];
        if (v < 0) continue;
        add_moments(w_out[j], v, outer);
        add_moments(w_in[j], v, inner);
      }
    }
    moments[kOutW] = outer.w;
    moments[kOutWI] = outer.wi;
    moments[kOutWII] = outer.wii;
    moments[kInW] = inner.w;
    moments[kInWI] = inner.wi;
    moments[kInWII] = inner.wii;
  }

  // Smoothing along the curve with an exponential kernel over the sample index. The six sums of a
  // point are one vector, added as such (the same operations on each sum as one at a time).
  const int reach = smoothing_reach_;
  const Real* kernel = smoothing_kernel_ + reach;  // kernel[j - k]
  for (int k = 0; k < n; ++k) {
    SideStats& st = stats_[camera][k];
    MomentSums sum = MomentSums::Zero();
    const int lo = std::max(0, k - reach);
    const int hi = std::min(n - 1, k + reach);
    for (int j = lo; j <= hi; ++j) sum += kernel[j - k] * moments_[j];
    st.valid = half_window_[camera][k] > 0 && sum[kOutW] > 0 && sum[kInW] > 0;
    if (!st.valid) continue;
    st.mean_out = sum[kOutWI] / sum[kOutW];
    st.mean_in = sum[kInWI] / sum[kInW];
    st.var_out = std::max<Real>(0, sum[kOutWII] / sum[kOutW] - st.mean_out * st.mean_out) +
                 params_.variance_floor;
    st.var_in = std::max<Real>(0, sum[kInWII] / sum[kInW] - st.mean_in * st.mean_in) +
                params_.variance_floor;
  }
}

// The data part of the Gauss-Newton system for one camera. The derivative of m_v with respect to
// phi is (m_out - m_in) a'(d) dd/dphi with dd/dphi = -n^T J. Since dd/dphi is the same for every
// pixel of a normal, the pixels reduce to two scalar sums per sample point (normal_sums_), which
// assemble_normal_equations turns into one rank-1 update each. Without the cost (the iterations'
// evaluations) the points go through accumulate_pair two at a time.
void Moccd::accumulate(int camera, bool with_cost, CameraTerms& terms) {
  const CameraContour& contour = contours_[camera];
  terms.cost = 0;
  terms.valid_samples = 0;
  const auto point_terms = [&](int k) {
    const SideStats& st = stats_[camera][k];
    const WindowWeights& weights = window_weights_[weights_of_[k]];
    const int h = half_window_[camera][k];
    PointTerms p;
    p.inv_sigma = static_cast<PixelReal>(1.0 / sigma_[camera][k]);
    p.mean_out = static_cast<PixelReal>(st.mean_out);
    p.mean_in = static_cast<PixelReal>(st.mean_in);
    p.var_out = static_cast<PixelReal>(st.var_out);
    p.var_in = static_cast<PixelReal>(st.var_in);
    p.contrast = static_cast<PixelReal>(st.mean_out - st.mean_in);
    p.assignment = weights.assignment + kMaxHalfWindow;
    p.density = weights.density + kMaxHalfWindow;
    p.centre = profile_[camera][k] + h;
    // Where the density is 0 a pixel adds exactly 0 to the normal sums: left out unless the
    // cost is wanted.
    p.first = with_cost ? -h : weights.first_slope;
    p.last = with_cost ? h : weights.last_slope;
    return p;
  };
  int waiting = -1;  // a point without its pair yet
  PointTerms waiting_terms{};
  for (int k = 0; k < contour.sample_count; ++k) {
    NormalSums& sums = normal_sums_[camera][k];
    sums = NormalSums{false, 0, 0, 0};
    if (half_window_[camera][k] == 0 || !stats_[camera][k].valid) continue;
    const PointTerms p = point_terms(k);
    if (with_cost) {
      PixelReal information = 0, pull = 0, cost = 0;
      add_pixels(p, p.first, p.last, true, information, pull, cost);
      sums.information = information;
      sums.pull = pull;
      terms.cost += cost;
    } else if (waiting < 0) {
      waiting = k;
      waiting_terms = p;
    } else {
      PixelReal information[2], pull[2];
      accumulate_pair(waiting_terms, p, information, pull);
      normal_sums_[camera][waiting].information = information[0];
      normal_sums_[camera][waiting].pull = pull[0];
      sums.information = information[1];
      sums.pull = pull[1];
      waiting = -1;
    }
  }
  if (waiting >= 0) {
    NormalSums& sums = normal_sums_[camera][waiting];
    PixelReal information = 0, pull = 0, cost = 0;
    add_pixels(waiting_terms, waiting_terms.first, waiting_terms.last, false, information, pull,
               cost);
    sums.information = information;
    sums.pull = pull;
  }
  for (int k = 0; k < contour.sample_count; ++k) {
    NormalSums& sums = normal_sums_[camera][k];
    sums.used = sums.information > 0;
    if (sums.used) ++terms.valid_samples;
  }
}

// Sums the sample points of every active camera into the data Hessian and gradient. With
// robust_tukey_c > 0 each point is weighted by Tukey's biweight of the displacement it alone asks
// for, on the scale of the median displacement over all points: a point whose edge the model
// cannot reach (the real limb is not a cone; clutter next to the silhouette) keeps pulling by the
// same few pixels however the fit moves, and would otherwise drag the weakly observed directions
// (depth, tilt) to compromise with it. This is iteratively reweighted least squares as edge-based
// trackers use it (RAPiD and its successors).
void Moccd::assemble_normal_equations(const Rig& rig) {
  data_gradient_.setZero();
  Real cut = 0;  // 0: every point weighs 1
  if (params_.robust_tukey_c > 0) {
    int n = 0;
    for (int c = 0; c < camera_count(rig); ++c) {
      if (!camera_active_[c]) continue;
      for (int k = 0; k < contours_[c].sample_count; ++k) {
        const NormalSums& sums = normal_sums_[c][k];
        if (sums.used) displacement_scratch_[n++] = std::abs(sums.pull / sums.information);
      }
    }
    if (n > 0) {
      std::nth_element(displacement_scratch_, displacement_scratch_ + n / 2, displacement_scratch_ + n);
      const Real scale = std::max(params_.robust_min_scale_px, 1.4826 * displacement_scratch_[n / 2]);
      cut = params_.robust_tukey_c * scale;
    }
  }
  int terms = 0;
  for (int c = 0; c < camera_count(rig); ++c) {
    if (!camera_active_[c]) continue;
    const CameraContour& contour = contours_[c];
    for (int k = 0; k < contour.sample_count; ++k) {
      NormalSums& sums = normal_sums_[c][k];
      if (!sums.used) continue;
      sums.weight = 1;
      if (cut > 0) {
        const Real u = (sums.pull / sums.information) / cut;
        sums.weight = std::abs(u) < 1 ? (1 - u * u) * (1 - u * u) : 0;
      }
      if (sums.weight == 0) continue;
      const ContourSample& s = contour.samples[k];
      const Row9 row = -(s.normal.transpose() * s.jacobian);
      data_gradient_.noalias() -= (sums.weight * sums.pull) * row.transpose();
      const Real scale = sums.weight * sums.information;
      for (int i = 0; i < kPhiDim; ++i) {
        hessian_rows_[terms][i] = row(i);
        hessian_scaled_rows_[terms][i] = scale * row(i);
      }
      ++terms;
    }
  }
  // H = sum of (scale row^T) row over the terms, each entry summed as Eigen adds such outer
  // products (entry (i, j) plus row_j times the scaled row_i) in the same order of terms, but
  // column by column, so that a column's sums stay in registers rather than all of H being
  // loaded and stored for every term.
  for (int j = 0; j < kPhiDim; ++j) {
    Real column[kPhiDim] = {};
    for (int t = 0; t < terms; ++t) {
      const Real factor = hessian_rows_[t][j];
      const Real* scaled = hessian_scaled_rows_[t];
      for (int i = 0; i < kPhiDim; ++i) column[i] += factor * scaled[i];
    }
    for (int i = 0; i < kPhiDim; ++i) data_hessian_(i, j) = column[i];
  }
}

// Confirmation of one camera: the share of its sample points whose profile has its best step
// edge within confirm_tolerance_px of the curve, and where that edge explains the profile better
// than a single grey level (Hanek uses the convergence of the fit as the confirmation; measured
// locally, it also says whether the fitted curve sits on image edges at all).
Real Moccd::confirmation_of(int camera) const {
  const CameraContour& contour = contours_[camera];
  int considered = 0;
  int confirmed = 0;
  for (int k = 0; k < contour.sample_count; ++k) {
    const int h = half_window_[camera][k];
    const SideStats& st = stats_[camera][k];
    if (h == 0 || !st.valid) continue;
    ++considered;
    const float* profile = profile_[camera][k];
    // Log-likelihood of each pixel under the outer side, the inner side and one pooled level.
    Real pool_w = 0, pool_s = 0, pool_ss = 0;  // pooled level over the whole profile
    for (int j = 0; j <= 2 * h; ++j) {
      if (profile[j] < 0) continue;
      pool_w += 1;
      pool_s += profile[j];
      pool_ss += Real(profile[j]) * profile[j];
    }
    if (pool_w < 4) continue;
    const Real pool_mean = pool_s / pool_w;
    const Real pool_var =
        std::max<Real>(0, pool_ss / pool_w - pool_mean * pool_mean) + params_.variance_floor;
    // Prefix sums of each pixel's log-likelihood under the inner side, the outer side and the
    // pooled level, so that every boundary position costs O(1).
    Real prefix_in[capacity::kMaxPixelsPerNormal + 1];
    Real prefix_out[capacity::kMaxPixelsPerNormal + 1];
    Real prefix_pool[capacity::kMaxPixelsPerNormal + 1];
    Real counted[capacity::kMaxPixelsPerNormal + 1];
    prefix_in[0] = prefix_out[0] = prefix_pool[0] = counted[0] = 0;
    const Real log_out = std::log(st.var_out);
    const Real log_in = std::log(st.var_in);
    const Real log_pool = std::log(pool_var);
    for (int j = 0; j <= 2 * h; ++j) {
      Real li = 0, lo = 0, lp = 0, n = 0;
      const Real v = profile[j];
      if (v >= 0) {
        li = -0.5 * ((v - st.mean_in) * (v - st.mean_in) / st.var_in + log_in);
        lo = -0.5 * ((v - st.mean_out) * (v - st.mean_out) / st.var_out + log_out);
        lp = -0.5 * ((v - pool_mean) * (v - pool_mean) / pool_var + log_pool);
        n = 1;
      }
      prefix_in[j + 1] = prefix_in[j] + li;
      prefix_out[j + 1] = prefix_out[j] + lo;
      prefix_pool[j + 1] = prefix_pool[j] + lp;
      counted[j + 1] = counted[j] + n;
    }
    const int last = 2 * h + 1;
    const int search = std::min(h - 2, static_cast<int>(params_.confirm_search_px / params_.pixel_step));
    Real best = -1e300;
    int best_b = h;
    // Boundary b: the edge lies between pixels b - 1 and b, at (b - h - 0.5) steps from the curve.
    // Those two pixels are the edge's own blur and belong to neither side, so both models leave
    // them out: pixels [0, b - 1) inside, [b + 1, last) outside.
    for (int b = h - search + 1; b <= h + search; ++b) {
      const Real step = prefix_in[b - 1] + (prefix_out[last] - prefix_out[b + 1]);
      const Real pooled = prefix_pool[last] - (prefix_pool[b + 1] - prefix_pool[b - 1]);
      const Real pixels = counted[last] - (counted[b + 1] - counted[b - 1]);
      const Real gain = pixels > 0 ? (step - pooled) / pixels : -1e300;
      if (gain > best) {
        best = gain;
        best_b = b;
      }
    }
    const Real edge_offset = (best_b - h - 0.5) * params_.pixel_step;
    const Real gain = best;
    if (std::abs(edge_offset) <= params_.confirm_tolerance_px && gain >= params_.confirm_min_gain) {
      ++confirmed;
    }
  }
  return considered > 0 ? static_cast<Real>(confirmed) / considered : 0;
}

// Separation of the two sides' grey values, averaged along the curve: |m_out - m_in| over the
// pooled standard deviation (a d-prime). Near zero on a flat view, several units on a clean edge.
Real Moccd::separation_of(int camera) const {
  const CameraContour& contour = contours_[camera];
  Real sum = 0;
  int n = 0;
  for (int k = 0; k < contour.sample_count; ++k) {
    const SideStats& st = stats_[camera][k];
    if (half_window_[camera][k] == 0 || !st.valid) continue;
    sum += std::abs(st.mean_out - st.mean_in) / std::sqrt(0.5 * (st.var_out + st.var_in));
    ++n;
  }
  return n > 0 ? sum / n : 0;
}

void Moccd::clamp_to_model_range(Phi& phi) const {
  wrap_phi_angles(phi);
  phi[kR1] = std::clamp(phi[kR1], params_.min_radius, params_.max_radius);
  phi[kR4] = std::clamp(phi[kR4], params_.min_radius, params_.max_radius);
  if (params_.max_wrist_bend > 0) limit_wrist_bend(phi, params_.max_wrist_bend);
}

int Moccd::camera_count(const Rig& rig) { return std::clamp(rig.camera_count, 0, capacity::kMaxCameras); }

// One pass over all cameras at `mean`: contours, profiles, statistics and the data part of the
// normal equations. Returns the failure that stops the fit, or kNone.
FitFailure Moccd::evaluate(const Rig& rig, const ImageView images[], const Phi& mean,
                           const PhiCov& cov, bool with_cost) {
  data_cost_ = 0;
  int total_valid = 0;
  int total_pixels = 0;
  int total_saturated = 0;
  bool any_geometry = false;
  result_.camera_mask = 0;
  result_.cameras_used = 0;
  CameraTerms terms;
  for (int c = 0; c < camera_count(rig); ++c) {
    camera_active_[c] = false;
    result_.valid_samples[c] = 0;
    if (!images[c].valid()) continue;
    const Status geometry = limb_.compute(mean, rig.cameras[c], contours_[c]);
    if (geometry == Status::kDegenerate) continue;
    any_geometry = true;
    if (!ok(geometry)) continue;
    if (!sample_normals(c, images[c], cov, &total_saturated, &total_pixels)) {
      return FitFailure::kNonFinite;
    }
    local_statistics(c);
    accumulate(c, with_cost, terms);
    if (terms.valid_samples < params_.min_valid_samples_per_camera) continue;
    camera_active_[c] = true;
    result_.valid_samples[c] = terms.valid_samples;
    result_.camera_mask = static_cast<std::uint8_t>(result_.camera_mask | (1u << c));
    ++result_.cameras_used;
    total_valid += terms.valid_samples;
    data_cost_ += terms.cost;
  }
  assemble_normal_equations(rig);
  result_.saturated_pixels = total_saturated;
  if (!any_geometry) return FitFailure::kDegenerateGeometry;
  if (total_pixels > 0 &&
      total_saturated > params_.max_saturated_share * static_cast<Real>(total_pixels)) {
    return FitFailure::kSaturated;
  }
  if (total_valid < params_.min_valid_samples_total) return FitFailure::kContourOutside;
  if (!data_hessian_.allFinite() || !data_gradient_.allFinite()) return FitFailure::kNonFinite;
  return FitFailure::kNone;
}

FitFailure Moccd::linearise(const Rig& rig, const ImageView images[], const Phi& at,
                            const PhiCov& cov, Linearisation& out) {
  const FitFailure failure = evaluate(rig, images, at, cov, true);
  out.hessian = data_hessian_;
  out.gradient = data_gradient_;
  out.cost = frozen_data_cost(rig, at);
  return failure;
}

// The data cost sum (I_v - m_v)^2 / s_v at `at`, with the pixels (positions and grey values), the
// side statistics, sigma and the pixel variances s_v all frozen at the last evaluation; only the
// signed distances d_v = n^T (v - c) follow the curve. Its gradient is what the Gauss-Newton step
// uses, so tests compare the two by finite differences.
Real Moccd::frozen_data_cost(const Rig& rig, const Phi& at) const {
  Real cost = 0;
  CameraContour moved;
  const GaussianTable& table = gaussian_table();
  for (int c = 0; c < camera_count(rig); ++c) {
    if (!camera_active_[c]) continue;
    if (!ok(limb_.compute(at, rig.cameras[c], moved))) return std::numeric_limits<Real>::infinity();
    const CameraContour& reference = contours_[c];
    for (int k = 0; k < reference.sample_count; ++k) {
      const int h = half_window_[c][k];
      const SideStats& st = stats_[c][k];
      const NormalSums& sums = normal_sums_[c][k];
      if (h == 0 || !st.valid || !sums.used) continue;
      const ContourSample& s0 = reference.samples[k];
      const ContourSample& s1 = moved.samples[k];
      const Real inv_sigma = 1.0 / sigma_[c][k];
      for (int j = -h; j <= h; ++j) {
        const Real v = profile_[c][k][j + h];
        if (v < 0) continue;
        const Real d0 = j * params_.pixel_step;
        const Vec2 pixel = s0.point + d0 * s0.normal;
        const Real d = s1.normal.dot(pixel - s1.point);
        Real a0, a, density;
        table.lookup(d0 * inv_sigma, &a0, &density);
        table.lookup(d * inv_sigma, &a, &density);
        const Real var = a0 * st.var_out + (1 - a0) * st.var_in;
        const Real residual = v - (a * st.mean_out + (1 - a) * st.mean_in);
        cost += sums.weight * residual * residual / var;
      }
    }
  }
  return cost;
}

const MoccdResult& Moccd::fit(const Rig& rig, const ImageView images[], const Phi& prior_mean,
                              const PhiCov& prior_cov) {
  result_ = MoccdResult{};
  result_.mean = prior_mean;
  result_.cov = prior_cov;

  if (!prior_mean.allFinite() || !all_finite(prior_cov)) {
    result_.failure = FitFailure::kNonFinite;
    return result_;
  }
  const Eigen::LDLT<PhiCov> prior_factor(prior_cov);
  if (prior_factor.info() != Eigen::Success || !prior_factor.isPositive() ||
      prior_factor.vectorD().minCoeff() <= 0) {
    result_.failure = FitFailure::kBadPrior;
    return result_;
  }
  const PhiCov prior_information = prior_factor.solve(PhiCov::Identity());

  const int cameras = camera_count(rig);
  int with_image = 0;
  for (int c = 0; c < cameras; ++c) with_image += images[c].valid() ? 1 : 0;
  if (with_image == 0) {
    result_.failure = FitFailure::kNoCameras;
    return result_;
  }

  Phi mean = prior_mean;
  clamp_to_model_range(mean);  // a prediction may extrapolate out of the model's range
  PhiCov cov = prior_cov;
  for (int iteration = 1; iteration <= params_.max_iterations; ++iteration) {
    const FitFailure failure = evaluate(rig, images, mean, cov, false);
    if (failure != FitFailure::kNone) {
      result_.failure = failure;
      result_.iterations = iteration - 1;
      return result_;
    }
    const Phi from_prior = phi_difference(mean, prior_mean);
    const PhiCov hessian = data_hessian_ + prior_information;
    const Phi gradient = data_gradient_ + prior_information * from_prior;
    const Eigen::LDLT<PhiCov> factor(hessian);
    if (factor.info() != Eigen::Success || !factor.isPositive() ||
        factor.vectorD().minCoeff() <= 0) {
      result_.failure = FitFailure::kDegenerateHessian;
      result_.iterations = iteration;
      return result_;
    }
    Phi step = -factor.solve(gradient);
    // Convergence is judged against the current (contracted) covariance, as Hanek does; the step
    // length is limited against the prior, which says how far the truth may be from the start.
    const Eigen::LDLT<PhiCov> cov_factor(cov);
    const Real step_norm = std::sqrt(std::max<Real>(0, step.dot(cov_factor.solve(step))));
    const Real prior_norm = std::sqrt(std::max<Real>(0, step.dot(prior_information * step)));
    if (!step.allFinite() || !std::isfinite(step_norm) || !std::isfinite(prior_norm)) {
      result_.failure = FitFailure::kNonFinite;
      result_.iterations = iteration;
      return result_;
    }
    if (prior_norm > params_.max_step_mahalanobis) step *= params_.max_step_mahalanobis / prior_norm;
    mean += step;
    clamp_to_model_range(mean);
    const PhiCov posterior = factor.solve(PhiCov::Identity());
    cov = params_.contraction * cov + (1 - params_.contraction) * posterior;
    cov = 0.5 * (cov + cov.transpose());
    result_.iterations = iteration;
    if (iteration >= params_.min_iterations && step_norm < params_.step_tolerance) {
      result_.converged = true;
      break;
    }
  }

  // Quality figures at the final estimate.
  const FitFailure failure = evaluate(rig, images, mean, cov, true);
  result_.mean = mean;
  result_.cov = cov;
  if (failure != FitFailure::kNone) {
    result_.failure = failure;
    return result_;
  }
  result_.information = (data_hessian_ * prior_cov).trace();
  const Phi from_prior = phi_difference(mean, prior_mean);
  result_.cost = data_cost_ + from_prior.dot(prior_information * from_prior);
  Real confirmation = 0, separation = 0;
  int weight = 0;
  for (int c = 0; c < cameras; ++c) {
    if (!camera_active_[c]) continue;
    confirmation += confirmation_of(c) * result_.valid_samples[c];
    separation += separation_of(c) * result_.valid_samples[c];
    weight += result_.valid_samples[c];
  }
  result_.confirmation = weight > 0 ? confirmation / weight : 0;
  result_.separation = weight > 0 ? separation / weight : 0;
  if (!std::isfinite(result_.cost) || !std::isfinite(result_.information)) {
    result_.failure = FitFailure::kNonFinite;
  } else if (result_.information < params_.min_information ||
             result_.separation < params_.min_separation) {
    result_.failure = FitFailure::kNoImageInformation;
  }
  return result_;
}

}  // namespace moccd
