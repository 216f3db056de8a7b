// moccd-eval: the paper's experiment (section 5) on any set of sequences. See usage_text().
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "moccd/eval/histogram.hpp"
#include "method_factory.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "sequence_run.hpp"

using namespace moccd;
using namespace moccd::eval;

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitUsage = 2;

}  // namespace

int main(int argc, char** argv) {
  EvalOptions options;
  std::string error;
  if (!parse_options(argc, argv, options, error)) {
    std::fprintf(stderr, "moccd-eval: %s\n", error.c_str());
    return kExitUsage;
  }
  if (options.help) {
    std::fputs(usage_text(), stdout);
    return 0;
  }

  // Every sequence is read and checked before anything runs: a wrong path fails at once.
  std::vector<SequenceJob> jobs(options.sequence_dirs.size());
  long total_frames = 0;
  int max_cameras = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!prepare_sequence(options.sequence_dirs[i], options, jobs[i], error)) {
      std::fprintf(stderr, "moccd-eval: %s\n", error.c_str());
      return kExitRunFailed;
    }
    total_frames += jobs[i].info.frames;
    max_cameras = std::max(max_cameras, jobs[i].rig.camera_count);
  }
  // A method that cannot be built (a reference method missing from the build) fails before work.
  if (make_method(options, error) == nullptr) {
    std::fprintf(stderr, "moccd-eval: %s\n", error.c_str());
    return kExitUsage;
  }

  EvalReport report;
  report.options = options;
  report.cameras = options.cameras;
  if (report.cameras.empty()) {
    for (int c = 0; c < max_cameras; ++c) {
      if ((options.tracker.config().camera_mask >> c) & 1u) report.cameras.push_back(c);
    }
  }
  const int cores = std::max(1u, std::thread::hardware_concurrency());
  report.threads = std::min<int>(options.threads > 0 ? options.threads : cores,
                                 static_cast<int>(jobs.size()));
  for (const SequenceJob& job : jobs) report.dirs.push_back(job.dir);
  report.runs.resize(jobs.size());

  std::atomic<std::size_t> next{0};
  std::atomic<long> frames_done{0};
  std::atomic<int> sequences_done{0};
  std::mutex mutex;
  std::condition_variable finished;
  const auto started = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (std::size_t i = next++; i < jobs.size(); i = next++) {
      report.runs[i] = run_sequence(jobs[i], options, frames_done);
      ++sequences_done;
      finished.notify_all();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < report.threads; ++t) pool.emplace_back(worker);
  Progress progress(total_frames, static_cast<int>(jobs.size()));
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (sequences_done.load() < static_cast<int>(jobs.size())) {
      finished.wait_for(lock, std::chrono::milliseconds(200));
      progress.update(frames_done.load(), sequences_done.load());
    }
  }
  for (std::thread& t : pool) t.join();
  progress.finish(frames_done.load(), sequences_done.load());
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  conclude(report);
  std::fputs(table_text(report).c_str(), stdout);

  int status = 0;
  for (const SequenceRun& run : report.runs) {
    if (!run.error.empty()) {
      std::fprintf(stderr, "moccd-eval: %s\n", run.error.c_str());
      status = kExitRunFailed;
    } else if (run.missing_images > 0) {
      std::fprintf(stderr, "moccd-eval: %s: %d images missing or unreadable, first: %s\n",
                   run.score.name.c_str(), run.missing_images, run.first_missing.c_str());
      status = kExitRunFailed;
    }
  }
  // Each output is written or its error reported; one that fails fails the run, the others still go.
  const auto report_write = [&](bool written, const char* label, const std::string& path) {
    if (written) {
      std::printf("%s: %s\n", label, path.c_str());
    } else {
      std::fprintf(stderr, "moccd-eval: %s\n", error.c_str());
      status = kExitRunFailed;
    }
  };
  if (!options.json_file.empty()) {
    report_write(write_text_file(options.json_file, json_text(report), error), "report", options.json_file);
  }
  if (!options.plot_file.empty()) {
    report_write(write_plot(histogram_drawing(report.summary, plot_title(report)), options.plot_file, error),
                 "histogram", options.plot_file);
  }
  if (!options.trace_file.empty()) {
    report_write(write_text_file(options.trace_file, trace_csv(report.runs), error), "trace", options.trace_file);
  }
  if (!options.bank_trace_file.empty()) {
    report_write(write_text_file(options.bank_trace_file, bank_trace_csv(report.runs), error), "bank trace",
                 options.bank_trace_file);
  }
  if (!options.overlay_dir.empty()) {
    int images = 0;
    for (const SequenceRun& run : report.runs) images += run.overlays_written;
    std::printf("overlays: %d images in %s/<sequence>/\n", images, options.overlay_dir.c_str());
  }
  return status;
}
