#include <cfenv>
#include <cmath>

#include "moccd/gaussian_table.hpp"

#include <CppUTest/TestHarness.h>

using moccd::gaussian_table;

TEST_GROUP(GaussianTable){};

TEST(GaussianTable, MatchesErfAndExpEverywhere) {
  double worst_cdf = 0, worst_density = 0;
  for (double u = -9; u <= 9; u += 0.000731) {
    double cdf, density;
    gaussian_table().lookup(u, &cdf, &density);
    worst_cdf = std::max(worst_cdf, std::abs(cdf - 0.5 * (1 + std::erf(u / std::sqrt(2.0)))));
    worst_density =
        std::max(worst_density, std::abs(density - std::exp(-0.5 * u * u) / std::sqrt(2 * M_PI)));
  }
  CHECK_TRUE(worst_cdf < 2e-6);
  CHECK_TRUE(worst_density < 2e-6);
  std::feclearexcept(FE_UNDERFLOW);
}

TEST(GaussianTable, SaturatesOutsideItsRange) {
  double cdf, density;
  gaussian_table().lookup(-1e9, &cdf, &density);
  DOUBLES_EQUAL(0, cdf, 0);
  DOUBLES_EQUAL(0, density, 0);
  gaussian_table().lookup(1e9, &cdf, &density);
  DOUBLES_EQUAL(1, cdf, 0);
  gaussian_table().lookup(std::nan(""), &cdf, &density);
  DOUBLES_EQUAL(0, cdf, 0);
  std::feclearexcept(FE_INVALID);
}
