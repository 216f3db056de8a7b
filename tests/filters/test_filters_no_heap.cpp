// The steady state of the bank's filtering: predict, the distance of each measurement from each
// prediction, Winner-Takes-All, and the update of every filter, over thousands of frames, with
// no heap allocation at all.
#include <Eigen/Dense>
#include <cmath>

#include "filter_test_support.hpp"
#include "heap_counter.hpp"
#include "moccd/kinematic_filter.hpp"
#include "moccd/winner_takes_all.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;

TEST_GROUP(FiltersNoHeap){};

TEST(FiltersNoHeap, BankStepsAllocateNothing) {
  const KinematicNoise noise;
  KinematicFilter filters[capacity::kMaxFilters];
  for (int m = 0; m < capacity::kMaxFilters; ++m) {
    CHECK(ok(filters[m].init(test::model_at(m), noise, test::typical_phi(),
                             test::diagonal_cov(noise.measurement_sigma))));
  }
  test::Gaussian gauss(42);
  PhiCov fit_cov = PhiCov::Identity() * 1e-4;
  fit_cov(0, 3) = fit_cov(3, 0) = 5e-5;
  int failures = 0;
  int winners[capacity::kMaxFilters] = {};
  moccd::test::HeapCounter heap;
  const int steps = test::test_count(5000, 500);
  for (int k = 0; k < steps; ++k) {
    Phi measured[capacity::kMaxFilters];
    WtaCandidate candidates[capacity::kMaxFilters];
    for (int m = 0; m < capacity::kMaxFilters; ++m) {
      if (!ok(filters[m].predict(0.04))) ++failures;
      // A stand-in for MOCCD i: the truth seen from this filter's start, with noise.
      measured[m] = test::typical_phi();
      measured[m](kP1x) += 0.2 * std::sin(0.05 * k) + 0.005 * gauss();
      measured[m](kBeta2) = wrap_angle(0.1 * k + 0.02 * gauss());
      Real distance = 0;
      if (!ok(filters[m].prediction_distance(measured[m], &distance))) ++failures;
      candidates[m] = WtaCandidate{true, 1.0 + 0.1 * gauss(), distance, 2.0 + 0.1 * gauss()};
    }
    const WtaDecision decision = winner_takes_all(candidates, capacity::kMaxFilters);
    if (decision.winner < 0) {
      ++failures;
      continue;
    }
    ++winners[decision.winner];
    for (KinematicFilter& f : filters) {
      if (!ok(f.update(measured[decision.winner], fit_cov))) ++failures;
    }
  }
  LONGS_EQUAL(0, heap.allocations());
  LONGS_EQUAL(0, failures);
  LONGS_EQUAL(steps, winners[0] + winners[1] + winners[2]);
}
