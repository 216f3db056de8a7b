// quadratic_form must give the bits of Eigen's row * cov * row.transpose(): the tracker's results
// follow every rounding of the sigma along each normal.
#include <cmath>
#include <cstring>
#include <random>

#include "moccd/quadratic_form.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;

namespace {

bool same_bits(Real a, Real b) { return std::memcmp(&a, &b, sizeof(Real)) == 0; }

// Values over several orders of magnitude and both signs, so that any other order of the sums
// rounds differently somewhere.
Real random_value(std::mt19937_64& rng) {
  std::uniform_real_distribution<Real> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-12, 12);
  return std::ldexp(mantissa(rng), exponent(rng));
}

}  // namespace

TEST_GROUP(QuadraticForm){};

TEST(QuadraticForm, SameBitsAsEigensExpression) {
  std::mt19937_64 rng(20261213);
  int different = 0, sequential_different = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    Row9 row;
    PhiCov cov;
    for (int i = 0; i < kPhiDim; ++i) row(i) = random_value(rng);
    for (int i = 0; i < kPhiDim * kPhiDim; ++i) cov(i) = random_value(rng);
    if (trial % 2 == 0) cov = (0.5 * (cov + cov.transpose())).eval();  // covariances are symmetric
    const Real eigen = row * cov * row.transpose();
    different += same_bits(quadratic_form(row, cov), eigen) ? 0 : 1;
    // The same sums left to right: shows that the inputs tell summation orders apart.
    Real sequential = 0;
    for (int j = 0; j < kPhiDim; ++j) {
      Real t = 0;
      for (int i = 0; i < kPhiDim; ++i) t += row(i) * cov(i, j);
      sequential += t * row(j);
    }
    sequential_different += same_bits(sequential, eigen) ? 0 : 1;
  }
  LONGS_EQUAL(0, different);
  CHECK_TRUE(sequential_different > 10000);
}

TEST(QuadraticForm, ZerosAndIdentity) {
  const Row9 row = Row9::LinSpaced(-4, 4);
  DOUBLES_EQUAL(row.squaredNorm(), quadratic_form(row, PhiCov::Identity()), 0);
  DOUBLES_EQUAL(0, quadratic_form(Row9::Zero(), PhiCov::Identity()), 0);
}
