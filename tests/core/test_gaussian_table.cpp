#include <cfenv>
#include <cmath>
#include <limits>

#include "moccd/gaussian_table.hpp"

#include <CppUTest/TestHarness.h>

using moccd::gaussian_table;
using moccd::GaussianTable;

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

// The largest double below kRange: u + kRange rounds up to 2 kRange, so the index is the table's
// last point, whose differences to the next are 0; nothing past the table is read. A table laid
// before infinities would show a read past its end as a NaN (0 times infinity), and the sanitizer
// build reports it as an overflow of the global table.
TEST(GaussianTable, TheLargestValueBelowTheRangeReadsNoEntryPastTheTable) {
  const double u = std::nextafter(GaussianTable::kRange, 0.0);
  CHECK(u < GaussianTable::kRange);
  DOUBLES_EQUAL(GaussianTable::kSize - 1, (u + GaussianTable::kRange) * GaussianTable::kStepsPerUnit, 0);
  struct Guarded {
    GaussianTable table;
    double after[4];
  };
  Guarded guarded;
  for (double& a : guarded.after) a = std::numeric_limits<double>::infinity();
  double cdf, density;
  const GaussianTable* const tables[] = {&guarded.table, &gaussian_table()};
  for (const GaussianTable* table : tables) {
    table->lookup(u, &cdf, &density);
    DOUBLES_EQUAL(1, cdf, 1e-15);
    DOUBLES_EQUAL(0, density, 1e-14);
  }
}

// The table stores each point's differences to the next; a lookup must give, bit for bit, the
// straightforward interpolation between the two points (what the MOCCD's results were computed
// with before), which this test rebuilds from std::erf and std::exp.
TEST(GaussianTable, InterpolatesExactlyAsBetweenItsTwoPoints) {
  // The points first, stored, then the interpolation between two stored points (as lookup() did
  // before): so that a target with fused multiply-add contracts the same expression here.
  static double cdf_points[GaussianTable::kSize], density_points[GaussianTable::kSize];
  for (int i = 0; i < GaussianTable::kSize; ++i) {
    const double u = -GaussianTable::kRange + static_cast<double>(i) / GaussianTable::kStepsPerUnit;
    cdf_points[i] = 0.5 * (1 + std::erf(u / std::sqrt(2.0)));
    density_points[i] = std::exp(-0.5 * u * u) / std::sqrt(2 * M_PI);
  }
  int checked = 0;
  for (double u = -7.99; u < 7.99; u += 0.000917) {
    const double x = (u + GaussianTable::kRange) * GaussianTable::kStepsPerUnit;
    const int i = static_cast<int>(x);
    const double f = x - i;
    const double cdf_expected = cdf_points[i] + f * (cdf_points[i + 1] - cdf_points[i]);
    const double density_expected =
        density_points[i] + f * (density_points[i + 1] - density_points[i]);
    double cdf, density;
    gaussian_table().lookup(u, &cdf, &density);
    DOUBLES_EQUAL(cdf_expected, cdf, 0);
    DOUBLES_EQUAL(density_expected, density, 0);
    ++checked;
  }
  CHECK_TRUE(checked > 17000);
  std::feclearexcept(FE_UNDERFLOW);
}

// The MOCCD's window weights check the range once per window and then call the *_in_range
// versions: inside the range they must give lookup()'s and bell()'s bits, and a density above 0
// (the window weights take the pixels inside the range as those whose density is not 0).
TEST(GaussianTable, TheInRangeVersionsGiveTheSameBitsAndADensityAboveZero) {
  const GaussianTable& table = gaussian_table();
  const double lowest = std::nextafter(-GaussianTable::kRange, 0.0);
  const double highest = std::nextafter(GaussianTable::kRange, 0.0);
  int checked = 0;
  const auto check = [&](double u) {
    double cdf, density, cdf_in, density_in;
    table.lookup(u, &cdf, &density);
    table.lookup_in_range(u, &cdf_in, &density_in);
    DOUBLES_EQUAL(cdf, cdf_in, 0);
    DOUBLES_EQUAL(density, density_in, 0);
    DOUBLES_EQUAL(table.bell(u), table.bell_in_range(u), 0);
    CHECK_TRUE(density_in > 0);
    ++checked;
  };
  check(lowest);
  check(highest);
  for (double u = -7.9999; u < GaussianTable::kRange; u += 0.000917) check(u);
  CHECK_TRUE(checked > 17000);
  std::feclearexcept(FE_UNDERFLOW);
}
