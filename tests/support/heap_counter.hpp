// Counts every heap allocation the process makes: malloc, calloc, realloc, the aligned variants,
// and operator new (which reaches malloc). The no-heap-after-init contract is asserted with it:
//
//   HeapCounter heap;
//   for (...) tracker.step(...);
//   LONGS_EQUAL(0, heap.allocations());
//
// Normal builds replace the malloc family (glibc supports this and routes its own calls through
// the replacement); sanitizer builds, whose runtime owns malloc, count through its allocation hook.
#pragma once

#include <cstdint>

namespace moccd {
namespace test {

// Allocations since process start, in every thread.
std::uint64_t total_heap_allocations();

class HeapCounter {
 public:
  HeapCounter();
  ~HeapCounter();
  HeapCounter(const HeapCounter&) = delete;
  HeapCounter& operator=(const HeapCounter&) = delete;

  // Allocations since construction (or the last restart()).
  std::uint64_t allocations() const;
  void restart();

 private:
  std::uint64_t start_;
  bool eigen_was_allowed_;
};

}  // namespace test
}  // namespace moccd
