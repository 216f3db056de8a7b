#include "heap_counter.hpp"

#include <Eigen/Core>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <malloc.h>

namespace {
std::atomic<std::uint64_t> g_allocations{0};
inline void count_one() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace

#if defined(MOCCD_SANITIZE)
// From the sanitizer runtime (GCC ships the function but not its header).
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t), void (*free_hook)(const volatile void*));

namespace {
void on_malloc(const volatile void*, std::size_t) { count_one(); }
void on_free(const volatile void*) {}
// Installed before main() so that even static initialisers are counted.
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace

#else
// glibc's own allocator, under the names it exports for exactly this purpose.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) {
  count_one();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  count_one();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  count_one();
  return __libc_realloc(pointer, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count_one();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count_one();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count_one();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *out = pointer;
  return 0;
}
void* valloc(std::size_t size) {
  count_one();
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) {
  count_one();
  return __libc_pvalloc(size);
}
void free(void* pointer) { __libc_free(pointer); }
}
#endif

namespace moccd {
namespace test {

std::uint64_t total_heap_allocations() { return g_allocations.load(std::memory_order_relaxed); }

HeapCounter::HeapCounter()
    : start_(total_heap_allocations()),
      eigen_was_allowed_(Eigen::internal::is_malloc_allowed()) {
  // Eigen asserts on any allocation of its own while this counter lives.
  Eigen::internal::set_is_malloc_allowed(false);
}

HeapCounter::~HeapCounter() { Eigen::internal::set_is_malloc_allowed(eigen_was_allowed_); }

std::uint64_t HeapCounter::allocations() const { return total_heap_allocations() - start_; }

void HeapCounter::restart() { start_ = total_heap_allocations(); }

}  // namespace test
}  // namespace moccd
