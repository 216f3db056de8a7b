// The standard normal CDF and density, tabulated: the MOCCD evaluates both for every pixel of
// every normal in every iteration, and std::erf / std::exp cost more than all the rest of that
// work together. Linear interpolation on 1/256 steps is accurate to 2e-6 (tested against std::erf),
// far below the grey-value noise the statistics see.
#pragma once

#include <cmath>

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
      cdf_[i] = 0.5 * (1 + std::erf(u / std::sqrt(2.0)));
      density_[i] = std::exp(-0.5 * u * u) / std::sqrt(2 * 3.14159265358979323846);
    }
    cdf_[kSize] = cdf_[kSize - 1];
    density_[kSize] = density_[kSize - 1];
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
    const Real x = (u + kRange) * kStepsPerUnit;
    const int i = static_cast<int>(x);
    const Real f = x - i;
    *cdf = cdf_[i] + f * (cdf_[i + 1] - cdf_[i]);
    *density = density_[i] + f * (density_[i + 1] - density_[i]);
  }

  // exp(-u^2 / 2), from the density.
  Real bell(Real u) const {
    Real cdf, density;
    lookup(u, &cdf, &density);
    return density * 2.50662827463100050242;  // sqrt(2 pi)
  }

 private:
  // One entry more than the points, a copy of the last: the largest double below kRange
  // (8 - 2^-50) gives u + kRange = 16 - 2^-50, which rounds to 16, so lookup() reads i + 1 = kSize
  // (with f = 0).
  Real cdf_[kSize + 1];
  Real density_[kSize + 1];
};

// Built once, before main(), by the static initialisation of the library.
const GaussianTable& gaussian_table();

}  // namespace moccd
