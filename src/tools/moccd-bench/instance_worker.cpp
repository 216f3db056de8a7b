#include "instance_worker.hpp"

namespace moccd {
namespace bench {

InstanceWorker::InstanceWorker() : thread_([this] { run(); }) {}

InstanceWorker::~InstanceWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_one();
  thread_.join();
}

void InstanceWorker::take_instances() {
  for (int i = next_.fetch_add(1); i < tracker_->instance_count(); i = next_.fetch_add(1)) {
    tracker_->measure(i, images_);
  }
}

void InstanceWorker::measure_all(Tracker& tracker, const ImageView images[]) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    tracker_ = &tracker;
    images_ = images;
    next_.store(0);
    worker_busy_ = true;
    ++generation_;
  }
  start_.notify_one();
  take_instances();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return !worker_busy_; });
}

void InstanceWorker::run() {
  unsigned seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    take_instances();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      worker_busy_ = false;
    }
    done_.notify_one();
  }
}

}  // namespace bench
}  // namespace moccd
