// The test runner's allocation bookkeeping (CppUTest's leak-checking operator new and delete) used
// by two threads at once, as the renderer, daemon and capture tests do with their worker threads.
// Unlocked, its table is corrupted now and then: "Deallocating non-allocated memory", a hang or a
// crash (4 of 10 runs of this test failed so, 3 of them with a segmentation fault, before
// support/main.cpp locked it).
#include <thread>
#include <vector>

#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

namespace {

// Replaces small blocks over and over: every round one new and one delete.
long churn(int rounds) {
  std::vector<std::vector<int>> held(16);
  long sum = 0;
  for (int i = 0; i < rounds; ++i) {
    std::vector<int>& v = held[static_cast<std::size_t>(i) % held.size()];
    v = std::vector<int>(static_cast<std::size_t>(1 + i % 7), 1);
    sum += v.back();
  }
  return sum;
}

}  // namespace

TEST_GROUP(ThreadedAllocations){};

TEST(ThreadedAllocations, TwoThreadsAllocatingAtOnceKeepTheLeakCheckerIntact) {
  const int rounds = moccd::test::test_count(2000000, 200000);
  long other_sum = 0;
  std::thread other([&] { other_sum = churn(rounds); });
  const long sum = churn(rounds);
  other.join();
  LONGS_EQUAL(rounds, sum);
  LONGS_EQUAL(rounds, other_sum);
}
