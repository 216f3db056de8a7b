// The standard normal CDF and density, tabulated: the MOCCD evaluates both for every pixel of
// every normal in every iteration, and std::erf / std::exp cost more than all the rest of that
// work together. Linear interpolation on 1/256 steps is accurate to 2e-6 (tested against std::erf),
// far below the grey-value noise the statistics see.
#pragma once

#include <cmath>
#include <cstddef>

#include "moccd/types.hpp"

namespace moccd {

class GaussianTable {
 public:
  static constexpr Real kRange = 8.0;          // |u| beyond this: cdf is 0 or 1, density 0
  static constexpr int kStepsPerUnit = 256;
  static constexpr int kSize = static_cast<int>(2 * kRange) * kStepsPerUnit + 1;

  GaussianTable() {
    for (int i = 0; i < kSize; ++i) {
      const Real u = -kRange + static_cast<Real>(i) / kStepsPerUnit;
      entries_[i].cdf = 0.5 * (1 + std::erf(u / std::sqrt(2.0)));
      entries_[i].density = std::exp(-0.5 * u * u) / std::sqrt(2 * 3.14159265358979323846);
    }
    // The differences of the stored points, in a second pass: computed from the points' formulas
    // in one expression, a target with fused multiply-add (aarch64) could contract them and round
    // differently from the subtraction of the two stored values that lookup() did before.
    for (int i = 0; i + 1 < kSize; ++i) {
      entries_[i].cdf_step = entries_[i + 1].cdf - entries_[i].cdf;
      entries_[i].density_step = entries_[i + 1].density - entries_[i].density;
    }
    entries_[kSize - 1].cdf_step = entries_[kSize - 1].density_step = 0;
  }

  // Phi(u) and phi(u) of the standard normal.
  void lookup(Real u, Real* cdf, Real* density) const {
    if (!(u > -kRange)) {
      *cdf = 0;
      *density = 0;
      return;
    }
    if (!(u < kRange)) {
      *cdf = 1;
      *density = 0;
      return;
    }
    lookup_in_range(u, cdf, density);
  }

  // lookup() for -kRange < u < kRange, which the caller has made sure of (the MOCCD's window
  // weights check it once per window instead of for every pixel).
  void lookup_in_range(Real u, Real* cdf, Real* density) const {
    const Real x = (u + kRange) * kStepsPerUnit;
    // The index in the width of a pointer, which indexes the table without a sign extension; the
    // same value as an int (0 <= x <= 2 kRange kStepsPerUnit).
    const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(x);
    const Real f = x - static_cast<Real>(i);
    const Entry& e = entries_[i];
    *cdf = e.cdf + f * e.cdf_step;
    *density = e.density + f * e.density_step;
  }

  // exp(-u^2 / 2), from the density.
  Real bell(Real u) const {
    Real cdf, density;
    lookup(u, &cdf, &density);
    return density * kSqrtTwoPi;
  }

  // bell() for -kRange < u < kRange.
  Real bell_in_range(Real u) const {
    Real cdf, density;
    lookup_in_range(u, &cdf, &density);
    return density * kSqrtTwoPi;
  }

 private:
  static constexpr Real kSqrtTwoPi = 2.50662827463100050242;
  // Point i with the differences to point i + 1, computed once here (the same subtraction the
  // interpolation would do at every lookup), side by side so that a lookup reads one cache line.
  // The last point's differences are 0: the largest double below kRange (8 - 2^-50) gives
  // u + kRange = 16 - 2^-50, which rounds to 16, so lookup() reads the last point (with f = 0).
  struct alignas(4 * sizeof(Real)) Entry {
    Real cdf, cdf_step, density, density_step;
  };
  Entry entries_[kSize];
};

// Built once, before main(), by the static initialisation of the library.
const GaussianTable& gaussian_table();

}  // namespace moccd
