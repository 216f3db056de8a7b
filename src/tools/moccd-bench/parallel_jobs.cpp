#include "parallel_jobs.hpp"

namespace moccd {
namespace bench {

ParallelJobs::ParallelJobs() : thread_([this] { worker_loop(); }) {}

ParallelJobs::~ParallelJobs() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_one();
  thread_.join();
}

void ParallelJobs::take_jobs() {
  for (int i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1)) job_(context_, i);
}

void ParallelJobs::run(int count, Job job, void* context) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = job;
    context_ = context;
    count_ = count;
    next_.store(0);
    worker_busy_ = true;
    ++generation_;
  }
  start_.notify_one();
  take_jobs();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !worker_busy_; });
}

void ParallelJobs::worker_loop() {
  unsigned seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    take_jobs();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      worker_busy_ = false;
    }
    done_.notify_one();
  }
}

}  // namespace bench
}  // namespace moccd
