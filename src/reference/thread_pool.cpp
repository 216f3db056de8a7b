#include "moccd/reference/thread_pool.hpp"

namespace moccd {
namespace reference {

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  if (threads <= 0) threads = 1;
  for (int slot = 1; slot < threads; ++slot) workers_.emplace_back([this, slot] { work(slot); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::block(int slot, int* begin, int* end) const {
  const int n = threads();
  *begin = static_cast<int>(static_cast<long long>(count_) * slot / n);
  *end = static_cast<int>(static_cast<long long>(count_) * (slot + 1) / n);
}

void ThreadPool::run(int count, const std::function<void(int, int)>& body) {
  if (workers_.empty()) {
    if (count > 0) body(0, count);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    count_ = count;
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  int begin, end;
  block(0, &begin, &end);
  if (end > begin) body(begin, end);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  body_ = nullptr;
}

void ThreadPool::work(int slot) {
  std::uint64_t seen = 0;
  for (;;) {
    const std::function<void(int, int)>* body;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [this, seen] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      body = body_;
    }
    int begin, end;
    block(slot, &begin, &end);
    if (end > begin) (*body)(begin, end);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --pending_;
    }
    done_.notify_one();
  }
}

}  // namespace reference
}  // namespace moccd
