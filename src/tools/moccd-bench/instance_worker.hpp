// A second thread for the tracker's MOCCD instances: created once, then each frame the caller and
// the worker take instances from a shared counter until all are measured (Tracker::measure(i)
// touches only instance i). Nothing allocates per frame; the hand-over is a mutex and two
// condition variables.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "moccd/tracker.hpp"

namespace moccd {
namespace bench {

class InstanceWorker {
 public:
  InstanceWorker();
  ~InstanceWorker();
  InstanceWorker(const InstanceWorker&) = delete;
  InstanceWorker& operator=(const InstanceWorker&) = delete;

  // Measures every instance of `tracker` on the images, here and on the worker, and returns when
  // all are done.
  void measure_all(Tracker& tracker, const ImageView images[]);

 private:
  void run();
  void take_instances();

  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  Tracker* tracker_ = nullptr;
  const ImageView* images_ = nullptr;
  std::atomic<int> next_{0};
  unsigned generation_ = 0;
  bool worker_busy_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace bench
}  // namespace moccd
