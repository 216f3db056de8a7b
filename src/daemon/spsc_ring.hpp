// A fixed-capacity single-producer single-consumer queue: one thread pushes, one thread pops, no
// locks and no heap. A full ring refuses the push; the producer decides what to drop. Paired with an
// eventfd (EventSignal) so the consumer can sleep until something arrives.
#pragma once

#include <atomic>
#include <cstddef>

namespace moccd {
namespace daemon {

template <typename T, std::size_t Capacity>
class SpscRing {
  static_assert(Capacity > 0, "a ring holds at least one element");

 public:
  // Producer side. False when the ring is full (nothing is written).
  bool push(const T& value) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail >= Capacity) return false;
    slots_[head % Capacity] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  // Consumer side. False when the ring is empty.
  bool pop(T& value) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    const std::size_t head = head_.load(std::memory_order_acquire);
    if (head == tail) return false;
    value = slots_[tail % Capacity];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  bool full() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire) >= Capacity;
  }
  std::size_t size() const {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  T slots_[Capacity] = {};
  // Free-running counters (wrap-around is harmless for unsigned arithmetic); apart, so the two
  // threads do not share a cache line.
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
};

}  // namespace daemon
}  // namespace moccd
