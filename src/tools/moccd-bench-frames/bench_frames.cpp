// moccd-bench-frames --sequence DIR [--frames N] [--filters 1|2|3] [--csv FILE] [--no-track]
//
// Replays the sequence through the file HAL in a loop (timestamps keep increasing across loops,
// the tracker sees the limb jump back at every wrap) and tracks N frames (default 300) with the
// paper's variant of that many filters (1 = {cv}, 2 = {ca, cv}, 3 = {ca, cv, cp}). Only
// Tracker::step is timed, CLOCK_MONOTONIC (wall) and CLOCK_THREAD_CPUTIME_ID (CPU of this thread,
// which leaves out the time other processes held the core) either side of it; the frame sets are
// read before. Prints the distribution of the frame times (key=value lines) and, with --csv, one row a
// frame (times, state, iterations, the reported phi), and a checksum of the reported poses to compare builds (host against aarch64). Under
// callgrind, --toggle-collect='moccd::Tracker::step*' counts the tracker alone. --no-track does
// everything but Tracker::step, so that a whole-process instruction count (qemu's plugin, see
// scripts/bench.sh) minus the same count with --no-track is the tracker's.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "file/file_capture.hpp"
#include "moccd/tracker.hpp"

namespace {

using namespace moccd;

struct Options {
  std::string sequence;
  int frames = 300;
  int filters = 3;
  std::string csv;
  bool track = true;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--sequence") == 0 && has_value) {
      o.sequence = argv[++i];
    } else if (std::strcmp(argv[i], "--frames") == 0 && has_value) {
      o.frames = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--filters") == 0 && has_value) {
      o.filters = std::atoi(argv[++i]);
    } else if (std::strcmp(argv[i], "--csv") == 0 && has_value) {
      o.csv = argv[++i];
    } else if (std::strcmp(argv[i], "--no-track") == 0) {
      o.track = false;
    } else {
      return false;
    }
  }
  return !o.sequence.empty() && o.frames >= 1 && o.filters >= 1 && o.filters <= 3;
}

TrackerConfig variant(int filters) {
  static const MotionModel kVariants[3][3] = {
      {MotionModel::kConstantVelocity},
      {MotionModel::kConstantAcceleration, MotionModel::kConstantVelocity},
      {MotionModel::kConstantAcceleration, MotionModel::kConstantVelocity,
       MotionModel::kConstantPosition}};
  TrackerConfig config;
  config.model_count = filters;
  for (int i = 0; i < filters; ++i) config.models[i] = kVariants[filters - 1][i];
  return config;
}

std::uint64_t now_ns(clockid_t clock) {
  timespec t;
  clock_gettime(clock, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(t.tv_nsec);
}

// Value at share q (0..1) of the sorted times, nearest rank.
double quantile(const std::vector<double>& sorted, double q) {
  const std::size_t i =
      std::min(sorted.size() - 1, static_cast<std::size_t>(q * static_cast<double>(sorted.size())));
  return sorted[i];
}

struct FrameRecord {
  std::uint64_t frame_index;
  double ms;      // wall
  double cpu_ms;  // CPU of the tracking thread
  TrackState state;
  int iterations;  // summed over the instances
  Real phi_sum;    // sum of the reported phi's components, to compare builds
  Phi phi;         // the reported phi, to compare builds frame by frame (--csv)
};

// Median, spread, the frames over 3 times the median and the worst frame, of one clock.
void print_distribution(const char* clock, const std::vector<FrameRecord>& records,
                        double FrameRecord::*time) {
  std::vector<double> sorted;
  sorted.reserve(records.size());
  double total = 0;
  for (const FrameRecord& r : records) {
    sorted.push_back(r.*time);
    total += r.*time;
  }
  std::sort(sorted.begin(), sorted.end());
  const double median = quantile(sorted, 0.5);
  long over = 0;
  const FrameRecord* worst = &records[0];
  for (const FrameRecord& r : records) {
    over += r.*time > 3 * median ? 1 : 0;
    if (r.*time > worst->*time) worst = &r;
  }
  std::printf("%s_median_ms=%.4f\n%s_mean_ms=%.4f\n%s_min_ms=%.4f\n%s_p10_ms=%.4f\n", clock, median,
              clock, total / static_cast<double>(records.size()), clock, sorted.front(), clock,
              quantile(sorted, 0.1));
  std::printf("%s_p90_ms=%.4f\n%s_p99_ms=%.4f\n%s_max_ms=%.4f\n", clock, quantile(sorted, 0.9),
              clock, quantile(sorted, 0.99), clock, sorted.back());
  std::printf("%s_frames_over_3x_median=%ld\n", clock, over);
  std::printf("%s_worst_frame_index=%llu\n%s_worst_frame_iterations=%d\n%s_worst_frame_state=%s\n",
              clock, static_cast<unsigned long long>(worst->frame_index), clock, worst->iterations,
              clock, track_state_name(worst->state));
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!parse(argc, argv, options)) {
    std::fprintf(stderr,
                 "usage: moccd-bench-frames --sequence DIR [--frames N] [--filters 1|2|3] [--csv FILE] "
                 "[--no-track]\n");
    return 2;
  }
  hal::FileCaptureConfig config;
  config.sequence_dir = options.sequence;
  config.loop = true;
  // Init time: the capture (its frame pool), the tracker and the records live on the heap.
  auto capture = std::make_unique<hal::FileCapture>(config);
  if (!ok(capture->init_status()) || !ok(capture->start())) {
    std::fprintf(stderr, "moccd-bench-frames: %s\n", capture->last_error().c_str());
    return 1;
  }
  auto tracker = std::make_unique<Tracker>();
  Message error;
  if (!ok(tracker->init(variant(options.filters), capture->rig(), capture->sequence().person,
                        capture->sequence().init, error))) {
    std::fprintf(stderr, "moccd-bench-frames: %s\n", error.c_str());
    return 1;
  }
  std::vector<FrameRecord> records(static_cast<std::size_t>(options.frames));
  for (FrameRecord& record : records) {
    const hal::FrameSet* set = nullptr;
    if (!ok(capture->acquire(&set, 1000))) {
      std::fprintf(stderr, "moccd-bench-frames: %s\n", capture->last_error().c_str());
      return 1;
    }
    ImageView images[capacity::kMaxCameras];
    for (int c = 0; c < set->camera_count && c < capacity::kMaxCameras; ++c) {
      if (set->cameras[c].present) images[c] = set->cameras[c].image;
    }
    TrackOutput out;
    const std::uint64_t c0 = now_ns(CLOCK_THREAD_CPUTIME_ID);
    const std::uint64_t t0 = now_ns(CLOCK_MONOTONIC);
    if (options.track) tracker->step(set->frame_index, set->timestamp_ns, images, out);
    const std::uint64_t t1 = now_ns(CLOCK_MONOTONIC);
    const std::uint64_t c1 = now_ns(CLOCK_THREAD_CPUTIME_ID);
    int iterations = 0;
    for (int i = 0; i < tracker->instance_count(); ++i) iterations += tracker->instance(i).result().iterations;
    record = FrameRecord{set->frame_index, static_cast<double>(t1 - t0) * 1e-6,
                         static_cast<double>(c1 - c0) * 1e-6, out.state, iterations, out.phi.sum(),
                         out.phi};
    capture->release(set);
  }
  capture->stop();

  std::printf("frames=%d\nfilters=%d\n", options.frames, options.filters);
  print_distribution("wall", records, &FrameRecord::ms);
  print_distribution("cpu", records, &FrameRecord::cpu_ms);
  long iterations = 0, tracking = 0;
  Real phi_sum = 0;
  for (const FrameRecord& r : records) {
    iterations += r.iterations;
    tracking += r.state == TrackState::kTracking ? 1 : 0;
    phi_sum += r.phi_sum;
  }
  // Two builds that do the same arithmetic print the same sum; a difference in the last digits
  // is floating-point rounding, a large one different tracks.
  std::printf("phi_checksum=%.12e\n", phi_sum);
  std::printf("iterations_per_frame=%.3f\ntracking_share=%.3f\n",
              static_cast<double>(iterations) / static_cast<double>(records.size()),
              static_cast<double>(tracking) / static_cast<double>(records.size()));
  if (!options.csv.empty()) {
    FILE* f = std::fopen(options.csv.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "moccd-bench-frames: cannot write %s\n", options.csv.c_str());
      return 1;
    }
    std::fprintf(f, "frame,wall_ms,cpu_ms,state,iterations");
    for (int i = 0; i < kPhiDim; ++i) std::fprintf(f, ",phi_%d", i);
    std::fprintf(f, "\n");
    for (const FrameRecord& r : records) {
      std::fprintf(f, "%llu,%.4f,%.4f,%s,%d", static_cast<unsigned long long>(r.frame_index), r.ms,
                   r.cpu_ms, track_state_name(r.state), r.iterations);
      for (int i = 0; i < kPhiDim; ++i) std::fprintf(f, ",%.17g", r.phi[i]);
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  return 0;
}
