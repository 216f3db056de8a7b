// Tracker frames on the rendered sequence: every filter variant (1, 2, 3 instances), the cost
// against work (sample points, window, cameras) for the three-filter variant, and the instances
// measured on two threads against one.
//
// Every benchmark iteration tracks the whole sequence once from the coarse initial pose (the
// re-initialisation is outside the timing); counters give the frames and the MOCCD iterations of a
// pass, so time / frames is the time per frame.
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_inputs.hpp"
#include "parallel_jobs.hpp"

namespace moccd {
namespace bench {
namespace {

// What the parallel jobs of one frame need: instance i of tracker measures images.
struct FrameJobs {
  Tracker* tracker;
  const ImageView* images;
  static void measure(void* context, int instance) {
    const FrameJobs* f = static_cast<const FrameJobs*>(context);
    f->tracker->measure(instance, f->images);
  }
};

void track_sequence(benchmark::State& state, const TrackerConfig& config, ParallelJobs* worker) {
  const Inputs& in = inputs();
  auto tracker = std::make_unique<Tracker>();
  Message error;
  long iterations = 0, fits = 0, confirmed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const Status init = tracker->init(config, in.rig, in.info.person, in.info.init, error);
    state.ResumeTiming();
    if (!ok(init)) {
      state.SkipWithError(error.c_str());
      return;
    }
    for (const Frame& frame : in.frames) {
      TrackOutput out;
      if (worker == nullptr) {
        tracker->step(frame.index, frame.timestamp_ns, frame.images, out);
      } else {
        tracker->predict(frame.timestamp_ns);
        FrameJobs jobs{tracker.get(), frame.images};
        worker->run(tracker->instance_count(), &FrameJobs::measure, &jobs);
        tracker->conclude(frame.index, frame.timestamp_ns, frame.images, out);
      }
      for (int i = 0; i < tracker->instance_count(); ++i) {
        iterations += tracker->instance(i).result().iterations;
      }
      fits += tracker->instance_count();
      confirmed += out.state == TrackState::kTracking ? 1 : 0;
    }
  }
  const double passes = static_cast<double>(state.iterations());
  state.counters["frames"] = static_cast<double>(in.frames.size());
  state.counters["iterations_per_fit"] = static_cast<double>(iterations) / static_cast<double>(fits);
  state.counters["tracking_share"] =
      static_cast<double>(confirmed) / (passes * static_cast<double>(in.frames.size()));
  state.counters["filters"] = config.model_count;
}

void BM_TrackerFrame(benchmark::State& state) {
  track_sequence(state, tracker_config(static_cast<int>(state.range(0))), nullptr);
}
BENCHMARK(BM_TrackerFrame)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_TrackerFrameSamples(benchmark::State& state) {
  TrackerConfig config = tracker_config(3);
  config.moccd.samples_per_camera = static_cast<int>(state.range(0));
  track_sequence(state, config, nullptr);
  state.counters["samples_per_camera"] = config.moccd.samples_per_camera;
}
BENCHMARK(BM_TrackerFrameSamples)->Arg(24)->Arg(48)->Arg(72)->Arg(96)->Unit(benchmark::kMillisecond);

// A fixed window instead of the one that follows the uncertainty: 2 h + 1 pixels per normal.
void BM_TrackerFrameWindow(benchmark::State& state) {
  TrackerConfig config = tracker_config(3);
  config.moccd.min_half_window = static_cast<int>(state.range(0));
  config.moccd.max_half_window = static_cast<int>(state.range(0));
  track_sequence(state, config, nullptr);
  state.counters["pixels_per_normal"] = 2 * static_cast<int>(state.range(0)) + 1;
}
BENCHMARK(BM_TrackerFrameWindow)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

void BM_TrackerFrameCameras(benchmark::State& state) {
  TrackerConfig config = tracker_config(3);
  const int cameras = static_cast<int>(state.range(0));
  config.camera_mask = static_cast<std::uint8_t>((1u << cameras) - 1u);
  track_sequence(state, config, nullptr);
  state.counters["cameras"] = cameras;
}
BENCHMARK(BM_TrackerFrameCameras)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// The instances on 1 or 2 threads (args: filters, threads), wall time. One thread runs the same
// three phases as two, without the worker.
void BM_TrackerParallel(benchmark::State& state) {
  const TrackerConfig config = tracker_config(static_cast<int>(state.range(0)));
  std::unique_ptr<ParallelJobs> worker;
  if (state.range(1) == 2) worker = std::make_unique<ParallelJobs>();
  if (worker) {
    track_sequence(state, config, worker.get());
  } else {
    track_sequence(state, config, nullptr);
  }
  state.counters["threads"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_TrackerParallel)
    ->Args({3, 1})
    ->Args({3, 2})
    ->Args({2, 1})
    ->Args({2, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The control for the figure above: what two threads gain on this machine at this moment for work
// that shares nothing (a few ms of arithmetic a job, two jobs an iteration, 1 or 2 threads).
void spin(void*, int) {
  double x = 0;
  for (int i = 0; i < 4000000; ++i) x += i * 1e-9;  // a serial chain of additions
  benchmark::DoNotOptimize(x);
}

void BM_MachineTwoJobs(benchmark::State& state) {
  std::unique_ptr<ParallelJobs> worker;
  if (state.range(0) == 2) worker = std::make_unique<ParallelJobs>();
  for (auto _ : state) {
    if (worker) {
      worker->run(2, &spin, nullptr);
    } else {
      spin(nullptr, 0);
      spin(nullptr, 1);
    }
  }
  state.counters["threads"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_MachineTwoJobs)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bench
}  // namespace moccd
