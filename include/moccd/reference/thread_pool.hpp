// A fixed pool of worker threads that runs one function over an index range, split into one
// contiguous block per thread, and returns when every block is done. The threads are started once
// and reused for every frame. Which thread computes which index never changes a result: the
// function must write only to its own indices.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace moccd {
namespace reference {

class ThreadPool {
 public:
  // threads <= 0: one per hardware thread. The calling thread works too, so threads - 1 are started.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  // Calls body(begin, end) on disjoint blocks covering [0, count); blocks until all are done.
  void run(int count, const std::function<void(int begin, int end)>& body);

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void work(int slot);
  void block(int slot, int* begin, int* end) const;

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  const std::function<void(int, int)>* body_ = nullptr;
  int count_ = 0;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace reference
}  // namespace moccd
