// The counter behind the no-heap contract must see every kind of allocation, or the contract's
// tests prove nothing. Each case allocates in a way real code might and expects to be caught.
#include <Eigen/Dense>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "heap_counter.hpp"
#include "moccd/types.hpp"

#include <CppUTest/TestHarness.h>

using moccd::test::HeapCounter;

namespace {

// Keeps the optimiser from removing an allocation whose result is otherwise unused.
void* volatile g_sink;
void keep(void* pointer) { g_sink = pointer; }

// A deliberately allocating "steady-state step": what the no-heap tests must reject.
std::size_t allocating_step(std::vector<double>& history, double sample) {
  history.push_back(sample);
  return history.size();
}

// A fixed-size step, as the tracker core is written: no allocation.
moccd::Real fixed_size_step(const moccd::PhiCov& a, const moccd::Phi& b) {
  const moccd::PhiCov spd = a * a.transpose() + moccd::PhiCov::Identity();
  const moccd::Phi x = spd.ldlt().solve(b);
  return x.norm();
}

}  // namespace

TEST_GROUP(HeapCounter){};

TEST(HeapCounter, CatchesOperatorNew) {
  HeapCounter heap;
  std::unique_ptr<int> p(new int(7));
  CHECK(heap.allocations() >= 1);
}

TEST(HeapCounter, CatchesMallocFamily) {
  HeapCounter heap;
  void* a = std::malloc(16);
  void* b = std::calloc(4, 4);
  void* c = std::realloc(nullptr, 32);
  void* d = nullptr;
  CHECK_EQUAL(0, posix_memalign(&d, 64, 128));
  keep(a);
  keep(b);
  keep(c);
  keep(d);
  CHECK(heap.allocations() >= 4);
  std::free(a);
  std::free(b);
  std::free(c);
  std::free(d);
}

TEST(HeapCounter, CatchesStandardContainers) {
  HeapCounter heap;
  std::string s(100, 'x');
  CHECK(heap.allocations() >= 1);
}

TEST(HeapCounter, RejectsAnAllocatingSteadyStateStep) {
  std::vector<double> history;
  HeapCounter heap;
  for (int i = 0; i < 100; ++i) allocating_step(history, i);
  CHECK(heap.allocations() > 0);
}

TEST(HeapCounter, AcceptsAFixedSizeSteadyStateStep) {
  moccd::PhiCov a = moccd::PhiCov::Random();
  moccd::Phi b = moccd::Phi::Random();
  moccd::Real sum = 0;
  HeapCounter heap;
  for (int i = 0; i < 1000; ++i) sum += fixed_size_step(a, b);
  LONGS_EQUAL(0, heap.allocations());
  CHECK(sum > 0);
}

TEST(HeapCounter, ArmsEigensOwnGuard) {
  HeapCounter heap;
  CHECK_FALSE(Eigen::internal::is_malloc_allowed());
}
