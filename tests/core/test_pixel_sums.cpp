// The MOCCD's two-lane pixel sums against the one-at-a-time loops they stand for, on random
// windows: the same bits where the compiler contracts no multiply-add (the host build; the
// tracker's results follow every rounding of these sums), and within the rounding of the
// contractions where it may (__FP_FAST_FMA: aarch64).
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "moccd/pixel_sums.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;

namespace {

#ifdef __FP_FAST_FMA
constexpr bool kMayContract = true;
#else
constexpr bool kMayContract = false;
#endif

constexpr int kMaxHalf = 40;
constexpr int kPixels = 2 * kMaxHalf + 1;

bool same_bits(PixelReal a, PixelReal b) { return std::memcmp(&a, &b, sizeof(PixelReal)) == 0; }

// Equal bits, or, where multiply-adds may be contracted, equal within the rounding of n terms
// whose magnitudes add up to scale (each contraction changes a term by at most one rounding).
void check_sum(PixelReal expected, PixelReal actual, PixelReal scale, int n) {
  if (kMayContract) {
    const PixelReal tolerance = (n + 1) * std::numeric_limits<PixelReal>::epsilon() * scale;
    DOUBLES_EQUAL(expected, actual, tolerance);
  } else {
    CHECK_TRUE(same_bits(expected, actual));
  }
}

// A window of 2 kMaxHalf + 1 pixels, j = -kMaxHalf..kMaxHalf at centre[j]: grey values in 0..1,
// about one in six without one (outside the image or saturated, as the MOCCD marks them), weights
// in 0..1 with some exactly 0 (beyond the distance weight's reach), the fuzzy assignment and its
// density as a window of some sigma has them.
struct RandomWindow {
  float profile[kPixels];
  PixelReal w_in[kPixels], w_out[kPixels], assignment[kPixels], density[kPixels];
  const float* centre() const { return profile + kMaxHalf; }
  const PixelReal* at(const PixelReal* array) const { return array + kMaxHalf; }

  explicit RandomWindow(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> unit(0, 1);
    const double sigma = 0.5 + 10 * unit(rng);
    for (int i = 0; i < kPixels; ++i) {
      const double u = unit(rng);
      profile[i] = u < 0.08 ? -1.0f : u < 0.16 ? -2.0f : static_cast<float>(unit(rng));
      w_in[i] = unit(rng) < 0.2 ? 0 : static_cast<PixelReal>(unit(rng));
      w_out[i] = unit(rng) < 0.2 ? 0 : static_cast<PixelReal>(unit(rng));
      const double d = (i - kMaxHalf) / sigma;
      assignment[i] = static_cast<PixelReal>(0.5 * (1 + std::erf(d / std::sqrt(2.0))));
      // 0 beyond 8 sigma, as in the MOCCD's table (and no underflow here)
      density[i] =
          std::abs(d) < 8 ? static_cast<PixelReal>(std::exp(-0.5 * d * d) / std::sqrt(2 * M_PI)) : 0;
    }
  }
};

// The side statistics of a sample point, as local_statistics leaves them (variances above the
// floor), and the pixels j = first..last of its window.
PointTerms random_point(const RandomWindow& window, int first, int last, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0, 1);
  PointTerms p;
  p.inv_sigma = static_cast<PixelReal>(1 / (0.5 + 10 * unit(rng)));
  p.mean_out = static_cast<PixelReal>(unit(rng));
  p.mean_in = static_cast<PixelReal>(unit(rng));
  p.var_out = static_cast<PixelReal>(1e-4 + 0.1 * unit(rng));
  p.var_in = static_cast<PixelReal>(1e-4 + 0.1 * unit(rng));
  p.contrast = p.mean_out - p.mean_in;
  p.assignment = window.at(window.assignment);
  p.density = window.at(window.density);
  p.centre = window.centre();
  p.first = first;
  p.last = last;
  return p;
}

// The magnitudes of add_pixels' terms over p's pixels, summed: the scale of its sums' rounding.
void term_scales(const PointTerms& p, PixelReal& information, PixelReal& pull) {
  information = pull = 0;
  for (int j = p.first; j <= p.last; ++j) {
    const PixelReal v = p.centre[j];
    if (!(v >= 0)) continue;
    const PixelReal a = p.assignment[j];
    const PixelReal slope = p.contrast * p.density[j] * p.inv_sigma;
    const PixelReal var = a * p.var_out + (1 - a) * p.var_in;
    information += std::abs(slope * slope / var);
    pull += std::abs(slope * (v - (a * p.mean_out + (1 - a) * p.mean_in)) / var);
  }
}

}  // namespace

TEST_GROUP(PixelSums){};

// Every half window 1..kMaxHalf, odd and even, on many windows; the one-at-a-time loop is the one
// local_statistics ran before the two lanes.
TEST(PixelSums, OneSidedMomentsAreTheOneAtATimeSums) {
  std::mt19937_64 rng(20261213);
  int trials = 0, reversed_different = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const RandomWindow window(rng);
    const int h = 1 + trial % kMaxHalf;
    const float* centre = window.centre();
    const PixelReal* w_in = window.at(window.w_in);
    const PixelReal* w_out = window.at(window.w_out);
    SideMoments inner, outer;
    one_sided_moments(centre, w_in, w_out, h, inner, outer);
    SideMoments inner_expected, outer_expected, inner_reversed, scale;
    for (int j = -h; j < 0; ++j) {
      if (centre[j] >= 0) add_moments(w_in[j], centre[j], inner_expected);
    }
    for (int j = 1; j <= h; ++j) {
      if (centre[j] >= 0) add_moments(w_out[j], centre[j], outer_expected);
    }
    for (int j = -1; j >= -h; --j) {
      if (centre[j] >= 0) add_moments(w_in[j], centre[j], inner_reversed);
    }
    for (int j = -h; j <= h; ++j) {
      if (centre[j] >= 0) add_moments(std::max(w_in[j], w_out[j]), centre[j], scale);
    }
    check_sum(inner_expected.w, inner.w, scale.w, h);
    check_sum(inner_expected.wi, inner.wi, scale.wi, h);
    check_sum(inner_expected.wii, inner.wii, scale.wii, h);
    check_sum(outer_expected.w, outer.w, scale.w, h);
    check_sum(outer_expected.wi, outer.wi, scale.wi, h);
    check_sum(outer_expected.wii, outer.wii, scale.wii, h);
    reversed_different += same_bits(inner_reversed.wii, inner_expected.wii) ? 0 : 1;
    ++trials;
  }
  LONGS_EQUAL(400, trials);
  // The inputs tell summation orders apart: the same pixels summed the other way round differ.
  CHECK_TRUE(reversed_different > 100);
}

// The pixel at j = 0 and the pixels without a grey value count for neither side.
TEST(PixelSums, OneSidedMomentsLeaveOutTheCentreAndPixelsWithoutValue) {
  const float profile[2 * 3 + 1] = {-1.0f, 0.25f, -2.0f, 0.5f, 0.75f, -1.0f, 1.0f};
  const PixelReal w[2 * 3 + 1] = {1, 0.5, 1, 1, 0.25, 1, 2};
  SideMoments inner, outer;
  one_sided_moments(profile + 3, w + 3, w + 3, 3, inner, outer);
  DOUBLES_EQUAL(0.5, inner.w, 0);
  DOUBLES_EQUAL(0.5 * 0.25, inner.wi, 0);
  DOUBLES_EQUAL(0.5 * 0.25 * 0.25, inner.wii, 0);
  DOUBLES_EQUAL(0.25 + 2, outer.w, 0);
  DOUBLES_EQUAL(0.25 * 0.75 + 2 * 1.0, outer.wi, 0);
  DOUBLES_EQUAL(0.25 * 0.75 * 0.75 + 2 * 1.0, outer.wii, 0);
  CHECK_FALSE(std::signbit(inner.w));
}

// Pairs of points with pixel ranges of every kind: equal and unequal lengths, odd and even, the
// shorter first or second, a point with no pixel at all (first > last, as a window whose density
// is 0 everywhere gives), each point's sums against add_pixels alone over its range.
TEST(PixelSums, AccumulatePairGivesEachPointsOneAtATimeSums) {
  std::mt19937_64 rng(1213);
  std::uniform_int_distribution<int> end(0, kMaxHalf);
  int trials = 0, empty = 0, equal_lengths = 0, odd = 0, even = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomWindow window0(rng), window1(rng);
    const auto range = [&](int& first, int& last) {
      if (end(rng) == 0) {
        first = 1;
        last = -1;
        return;
      }
      first = -end(rng);
      last = end(rng);
    };
    int first0, last0, first1, last1;
    range(first0, last0);
    range(first1, last1);
    if (trial % 5 == 0) {  // equal lengths, at different places
      first1 = first0 + (trial % 3) - 1;
      last1 = last0 + (trial % 3) - 1;
      if (last1 > kMaxHalf || first1 < -kMaxHalf) first1 = first0, last1 = last0;
    }
    const PointTerms p0 = random_point(window0, first0, last0, rng);
    const PointTerms p1 = random_point(window1, first1, last1, rng);
    PixelReal information[2], pull[2];
    accumulate_pair(p0, p1, information, pull);
    const PointTerms* points[2] = {&p0, &p1};
    for (int lane = 0; lane < 2; ++lane) {
      const PointTerms& p = *points[lane];
      PixelReal information_expected = 0, pull_expected = 0, cost = 0;
      add_pixels(p, p.first, p.last, false, information_expected, pull_expected, cost);
      PixelReal information_scale, pull_scale;
      term_scales(p, information_scale, pull_scale);
      const int n = std::max(0, p.last - p.first + 1);
      check_sum(information_expected, information[lane], information_scale, n);
      check_sum(pull_expected, pull[lane], pull_scale, n);
      CHECK_FALSE(std::signbit(information[lane]));
      LONGS_EQUAL(0, cost);
      empty += n == 0 ? 1 : 0;
      odd += n % 2 == 1 ? 1 : 0;
      even += n > 0 && n % 2 == 0 ? 1 : 0;
    }
    equal_lengths += last0 - first0 == last1 - first1 ? 1 : 0;
    ++trials;
  }
  LONGS_EQUAL(2000, trials);
  CHECK_TRUE(empty > 50);
  CHECK_TRUE(equal_lengths > 300);
  CHECK_TRUE(odd > 1000);
  CHECK_TRUE(even > 1000);
}

// A point's pixels summed the other way round give other bits: exact equality above is a real test
// of the order, not of values too coarse to show one.
TEST(PixelSums, TheRandomPointsTellSummationOrdersApart) {
  std::mt19937_64 rng(1214);
  int different = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const RandomWindow window(rng);
    const PointTerms p = random_point(window, -kMaxHalf, kMaxHalf, rng);
    PixelReal information = 0, pull = 0, cost = 0;
    add_pixels(p, p.first, p.last, false, information, pull, cost);
    PixelReal pull_reversed = 0, unused = 0;
    for (int j = p.last; j >= p.first; --j) add_pixels(p, j, j, false, unused, pull_reversed, cost);
    different += same_bits(pull, pull_reversed) ? 0 : 1;
  }
  CHECK_TRUE(different > 50);
}
