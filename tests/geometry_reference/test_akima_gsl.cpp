// moccd::Akima against GSL's gsl_interp_akima (non-periodic), which nobody here wrote: values and
// first derivatives at many points, on random and adversarial knots (collinear runs, repeated
// slopes, sharp corners, steps, uneven spacing), 5 to 13 knots. And the dual-number derivatives
// with respect to the knot values, which the contour Jacobian rests on, against central
// differences of GSL itself.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <random>
#include <vector>

#include "moccd/akima.hpp"
#include "moccd/dual.hpp"

#include <CppUTest/TestHarness.h>

using moccd::Akima;
using moccd::Dual;
using moccd::Real;

namespace {

constexpr int kMaxKnots = 13;

// GSL's Akima through (x, y); evaluates value and derivative.
class GslAkima {
 public:
  GslAkima(const double* x, const double* y, int n) : x_(x, x + n), y_(y, y + n) {
    interp_ = gsl_interp_alloc(gsl_interp_akima, n);
    gsl_interp_init(interp_, x_.data(), y_.data(), n);
  }
  ~GslAkima() { gsl_interp_free(interp_); }
  GslAkima(const GslAkima&) = delete;
  GslAkima& operator=(const GslAkima&) = delete;
  double eval(double x) const { return gsl_interp_eval(interp_, x_.data(), y_.data(), x, nullptr); }
  double deriv(double x) const { return gsl_interp_eval_deriv(interp_, x_.data(), y_.data(), x, nullptr); }

 private:
  std::vector<double> x_, y_;
  gsl_interp* interp_;
};

struct Knots {
  int n;
  double x[kMaxKnots];
  double y[kMaxKnots];
};

// Compares at every knot, at interval midpoints and at random points; tolerance relative to the
// data's scale (both implementations do the same arithmetic, so the difference is rounding).
void compare(const Knots& k, std::mt19937& rng, int* compared) {
  Akima<Real> ours;
  CHECK(ours.init(k.x, k.y, k.n));
  const GslAkima gsl(k.x, k.y, k.n);
  double scale = 0;
  double slope_scale = 0;
  for (int i = 0; i < k.n; ++i) scale = std::max(scale, std::abs(k.y[i]));
  for (int i = 0; i + 1 < k.n; ++i) {
    slope_scale = std::max(slope_scale, std::abs((k.y[i + 1] - k.y[i]) / (k.x[i + 1] - k.x[i])));
  }
  std::vector<double> points(k.x, k.x + k.n);
  for (int i = 0; i + 1 < k.n; ++i) points.push_back(0.5 * (k.x[i] + k.x[i + 1]));
  std::uniform_real_distribution<double> u(k.x[0], k.x[k.n - 1]);
  for (int i = 0; i < 50; ++i) points.push_back(u(rng));
  for (double x : points) {
    Real derivative;
    const Real value = ours.eval(x, &derivative);
    DOUBLES_EQUAL(gsl.eval(x), value, 1e-14 * (1 + scale));
    DOUBLES_EQUAL(gsl.deriv(x), derivative, 1e-13 * (1 + slope_scale));
    ++*compared;
  }
}

Knots random_knots(std::mt19937& rng, int n) {
  Knots k;
  k.n = n;
  std::uniform_real_distribution<double> step(0.05, 3.0), value(-10, 10);
  double x = value(rng);
  for (int i = 0; i < n; ++i) {
    k.x[i] = x;
    k.y[i] = value(rng);
    x += step(rng);
  }
  return k;
}

}  // namespace

TEST_GROUP(AkimaAgainstGsl) {
  void setup() override { gsl_set_error_handler_off(); }
};

TEST(AkimaAgainstGsl, RandomData) {
  std::mt19937 rng(1);
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    compare(random_knots(rng, 5 + trial % 9), rng, &compared);
  }
  CHECK(compared > 400 * 60);
}

TEST(AkimaAgainstGsl, AdversarialData) {
  std::mt19937 rng(2);
  int compared = 0;
  for (int n = 5; n <= kMaxKnots; ++n) {
    Knots k;
    k.n = n;
    // A straight line: every weight vanishes.
    for (int i = 0; i < n; ++i) {
      k.x[i] = 0.7 * i;
      k.y[i] = 2.0 - 1.5 * k.x[i];
    }
    compare(k, rng, &compared);
    // A collinear run in the middle of random data.
    k = random_knots(rng, n);
    for (int i = 1; i < n - 1 && i < 5; ++i) k.y[i] = k.y[1] + 0.8 * (k.x[i] - k.x[1]);
    compare(k, rng, &compared);
    // Repeated slopes: a zigzag of equal amplitude on equal spacing.
    for (int i = 0; i < n; ++i) {
      k.x[i] = i;
      k.y[i] = (i % 2) ? 1.0 : -1.0;
    }
    compare(k, rng, &compared);
    // Two equal slopes, then two other equal slopes: both Akima weights vanish at the corner.
    for (int i = 0; i < n; ++i) {
      k.x[i] = 0.5 * i;
      k.y[i] = i < n / 2 ? 0.0 : 3.0 * (i - n / 2);
    }
    compare(k, rng, &compared);
    // A sharp corner (a V) with uneven spacing.
    for (int i = 0; i < n; ++i) {
      k.x[i] = i * i * 0.1 + i;
      k.y[i] = std::abs(k.x[i] - k.x[n / 2]);
    }
    compare(k, rng, &compared);
    // A step.
    for (int i = 0; i < n; ++i) {
      k.x[i] = i;
      k.y[i] = i < n / 2 ? 0.0 : 1.0;
    }
    compare(k, rng, &compared);
    // Very uneven spacing (ratios of 1e4) and large offsets.
    for (int i = 0; i < n; ++i) {
      k.x[i] = 1000.0 + (i % 2 ? 1e-3 : 10.0) * i;
      k.y[i] = 500.0 + std::sin(1.7 * i);
    }
    std::sort(k.x, k.x + n);
    compare(k, rng, &compared);
  }
  CHECK(compared > 9 * 7 * 50);
}

TEST(AkimaAgainstGsl, RejectsBadKnots) {
  double x[kMaxKnots + 1], y[kMaxKnots + 1];
  for (int i = 0; i <= kMaxKnots; ++i) {
    x[i] = i;
    y[i] = i * i;
  }
  Akima<Real> a;
  CHECK_FALSE(a.init(x, y, 4));               // too few: Akima needs two slopes on each side
  CHECK_FALSE(a.init(x, y, kMaxKnots + 1));   // over capacity
  x[3] = x[2];
  CHECK_FALSE(a.init(x, y, 8));               // not strictly increasing
  // GSL refuses the same knots.
  gsl_interp* gsl = gsl_interp_alloc(gsl_interp_akima, 8);
  CHECK(gsl_interp_init(gsl, x, y, 8) != GSL_SUCCESS);
  gsl_interp_free(gsl);
}

TEST(AkimaAgainstGsl, DualDerivativesMatchDifferencesOfGsl) {
  // d value / d y_j and d value / d x_j of the interpolant at fixed evaluation points: what the
  // contour Jacobian needs. Central differences of GSL itself are the reference.
  std::mt19937 rng(3);
  using D = Dual<2 * kMaxKnots>;
  int compared = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 5 + trial % 9;
    const Knots k = random_knots(rng, n);
    D x[kMaxKnots], y[kMaxKnots];
    for (int i = 0; i < n; ++i) {
      x[i] = D::variable(k.x[i], i);
      y[i] = D::variable(k.y[i], kMaxKnots + i);
    }
    Akima<D> ours;
    CHECK(ours.init(x, y, n));
    std::uniform_real_distribution<double> u(k.x[0], k.x[n - 1]);
    for (int p = 0; p < 5; ++p) {
      const double at = u(rng);
      const D value = ours.eval(D(at));
      const double h = 1e-6;
      for (int j = 0; j < n; ++j) {
        for (int which = 0; which < 2; ++which) {
          Knots plus = k, minus = k;
          (which ? plus.y : plus.x)[j] += h;
          (which ? minus.y : minus.x)[j] -= h;
          // Moving a knot across the evaluation point changes the interval: skip those.
          if ((plus.x[j] > at) != (minus.x[j] > at)) continue;
          const GslAkima a(plus.x, plus.y, n), b(minus.x, minus.y, n);
          const double numeric = (a.eval(at) - b.eval(at)) / (2 * h);
          const double analytic = value.d[which ? kMaxKnots + j : j];
          // Values of order 10 over spacings of order 1: derivatives of order 10 to 100; the
          // differences are good to about 1e-8 relative.
          DOUBLES_EQUAL(numeric, analytic, 1e-6 * (1 + std::abs(analytic)));
          ++compared;
        }
      }
    }
  }
  CHECK(compared > 4000);
}
