// A second thread for independent jobs of a frame, such as the tracker's MOCCD instances
// (Tracker::measure(i) touches only instance i): created once, then each run() the caller and the
// worker take job indices from a shared counter until all are done. Nothing allocates per run; the
// hand-over is a mutex and two condition variables.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace moccd {
namespace bench {

class ParallelJobs {
 public:
  using Job = void (*)(void* context, int index);

  ParallelJobs();
  ~ParallelJobs();
  ParallelJobs(const ParallelJobs&) = delete;
  ParallelJobs& operator=(const ParallelJobs&) = delete;

  // Runs job(context, i) for i = 0..count-1, here and on the worker; returns when all are done.
  void run(int count, Job job, void* context);

 private:
  void worker_loop();
  void take_jobs();

  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  Job job_ = nullptr;
  void* context_ = nullptr;
  int count_ = 0;
  std::atomic<int> next_{0};
  unsigned generation_ = 0;
  bool worker_busy_ = false;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace bench
}  // namespace moccd
