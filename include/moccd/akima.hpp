// Akima's interpolation (H. Akima, J. ACM 17(4), 1970): a piecewise cubic through the knots whose
// slope at each knot is a weighted mean of the neighbouring chord slopes, with weights that make
// it follow straight runs and keep corners local (no overshoot as with a global cubic spline).
//
// It reproduces GSL's gsl_interp_akima (non-periodic) exactly, so it can be tested against it:
// - end conditions: two extra chord slopes on each side extrapolated linearly,
//   m[-1] = 2 m[0] - m[1], m[-2] = 3 m[0] - 2 m[1], and the same at the right end;
// - where both weights of a knot vanish (two equal neighbouring slopes on both sides), GSL's
//   conventions: an interval whose left knot is such gets the straight chord (b = m[i], c = d = 0),
//   and a right knot that is such takes the interval's own chord slope.
// Fixed capacity, no heap; a template on the scalar so dual numbers carry derivatives through it.
#pragma once

#include <cmath>

#include "moccd/capacity.hpp"
#include "moccd/dual.hpp"
#include "moccd/types.hpp"

namespace moccd {

template <typename T, int MaxKnots = capacity::kOutlinePoints>
class Akima {
 public:
  // Akima needs two chord slopes on each side of an interval: at least five knots (as GSL).
  static constexpr int kMinKnots = 5;

  // Knots with strictly increasing x. False (and unusable) for too few or too many knots or
  // x not strictly increasing; the caller checks.
  bool init(const T* x, const T* y, int n) {
    using std::abs;  // Real's abs; Dual's is found by argument-dependent lookup
    n_ = 0;
    if (n < kMinKnots || n > MaxKnots) return false;
    for (int i = 0; i + 1 < n; ++i) {
      if (!(value_of(x[i + 1]) > value_of(x[i]))) return false;
    }
    for (int i = 0; i < n; ++i) {
      x_[i] = x[i];
      y_[i] = y[i];
    }
    // Chord slopes, stored with an offset of two so that m(-2) .. m(n) are addressable.
    T slopes[MaxKnots + 3];
    auto m = [&slopes](int i) -> T& { return slopes[i + 2]; };
    for (int i = 0; i + 1 < n; ++i) m(i) = (y[i + 1] - y[i]) / (x[i + 1] - x[i]);
    m(-2) = 3.0 * m(0) - 2.0 * m(1);
    m(-1) = 2.0 * m(0) - m(1);
    m(n - 1) = 2.0 * m(n - 2) - m(n - 3);
    m(n) = 3.0 * m(n - 2) - 2.0 * m(n - 3);

    // Akima's slope at each knot i = 0..n-1 from its weights |m(i+1) - m(i)| and
    // |m(i-1) - m(i-2)|, computed once: interval i uses it at its left knot and interval i - 1 at
    // its right knot, as they did when each interval computed both. A knot whose weights both
    // vanish has none (GSL's conventions above).
    T weight_sums[MaxKnots];
    T knot_slopes[MaxKnots];
    for (int i = 0; i < n; ++i) {
      weight_sums[i] = abs(m(i + 1) - m(i)) + abs(m(i - 1) - m(i - 2));
      if (value_of(weight_sums[i]) == 0) continue;
      const T alpha = abs(m(i - 1) - m(i - 2)) / weight_sums[i];
      knot_slopes[i] = (1.0 - alpha) * m(i - 1) + alpha * m(i);
    }
    for (int i = 0; i + 1 < n; ++i) {
      if (value_of(weight_sums[i]) == 0) {
        b_[i] = m(i);
        c_[i] = 0.0;
        d_[i] = 0.0;
        continue;
      }
      const T h = x[i + 1] - x[i];
      const T& slope_left = knot_slopes[i];
      const T& slope_right = value_of(weight_sums[i + 1]) == 0 ? m(i) : knot_slopes[i + 1];
      b_[i] = slope_left;
      c_[i] = (3.0 * m(i) - 2.0 * slope_left - slope_right) / h;
      d_[i] = (slope_left + slope_right - 2.0 * m(i)) / (h * h);
    }
    n_ = n;
    return true;
  }

  int size() const { return n_; }
  const T& knot_x(int i) const { return x_[i]; }

  // The interval [x_i, x_i+1] holding x, clamped to the first and last interval (so x beyond the
  // ends extrapolates that interval's cubic, and x equal to the last knot uses the last interval).
  int interval(Real x) const {
    int lo = 0, hi = n_ - 1;
    while (hi > lo + 1) {
      const int mid = (lo + hi) / 2;
      if (value_of(x_[mid]) > x) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return lo;
  }

  // Value at x, and optionally the derivative d y / d x there.
  T eval(const T& x, T* derivative = nullptr) const {
    const int i = interval(value_of(x));
    const T dx = x - x_[i];
    if (derivative != nullptr) *derivative = b_[i] + dx * (2.0 * c_[i] + 3.0 * d_[i] * dx);
    return y_[i] + dx * (b_[i] + dx * (c_[i] + d_[i] * dx));
  }

  // Value at x, and the value alone of the derivative d y / d x there: for a dual T the
  // derivative's own derivatives are not computed (the contour needs the tangent, not its
  // Jacobian). The slope is the value part of eval()'s derivative, bit for bit.
  T eval_with_slope(const T& x, Real* slope) const {
    return eval_with_slope_in(interval(value_of(x)), x, slope);
  }

  // eval_with_slope() in interval i, which must be interval(value_of(x)): for curves that share
  // their knots' x (the contour's two coordinates over one curve parameter), found once for both.
  T eval_with_slope_in(int i, const T& x, Real* slope) const {
    const T dx = x - x_[i];
    const Real dxv = value_of(dx);
    *slope = value_of(b_[i]) + dxv * (2.0 * value_of(c_[i]) + 3.0 * value_of(d_[i]) * dxv);
    return y_[i] + dx * (b_[i] + dx * (c_[i] + d_[i] * dx));
  }

 private:
  T x_[MaxKnots];
  T y_[MaxKnots];
  T b_[MaxKnots];  // cubic on interval i: y_i + b dx + c dx^2 + d dx^3
  T c_[MaxKnots];
  T d_[MaxKnots];
  int n_ = 0;
};

}  // namespace moccd
