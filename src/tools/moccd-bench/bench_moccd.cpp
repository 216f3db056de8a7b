// Benchmarks of the MOCCD on the rendered sequence: one fit from the starts the tracker gives its
// instances; fits with a fixed number of iterations (the difference of 2 and 1 iterations is one
// iteration); and the cost against work, the sample points K, the window (pixels per normal) and
// the cameras, each with the pixels the fits sampled so the time per pixel can be read off.
//
// Every benchmark iteration fits all inputs once; the counters give the totals of one pass (fits,
// pixels, evaluations), so time / counter is the time per fit or per pixel.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "bench_inputs.hpp"
#include "fit_work.hpp"

namespace moccd {
namespace bench {
namespace {

// One configuration of the MOCCD and the inputs it fits, with the work of a pass.
struct FitSet {
  MoccdParams params;
  int cameras = 3;
  std::vector<const FitInput*> fits;  // those whose fit is usable under params
  long pixels = 0;
  long evaluations = 0;
  long iterations = 0;
  long replay_mismatches = 0;  // fits whose replayed iterates did not end where the fit did
};

FitSet make_fit_set(const MoccdParams& params, int cameras) {
  const Inputs& in = inputs();
  FitSet set;
  set.params = params;
  set.cameras = cameras;
  auto scratch = std::make_unique<Moccd>();
  for (const FitInput& fit : in.fits) {
    ImageView images[capacity::kMaxCameras];
    first_cameras(in.frames[static_cast<std::size_t>(fit.frame)], cameras, images);
    const FitWork work =
        fit_work(params, in.info.person, in.rig, images, fit.prior_mean, fit.prior_cov, *scratch);
    if (!work.usable) continue;
    set.fits.push_back(&fit);
    set.pixels += work.pixels;
    set.evaluations += work.evaluations;
    set.iterations += work.iterations;
    set.replay_mismatches += work.replay_matches ? 0 : 1;
  }
  return set;
}

void run_fit_set(benchmark::State& state, const FitSet& set) {
  const Inputs& in = inputs();
  auto moccd = std::make_unique<Moccd>();
  Message error;
  if (set.fits.empty() || !ok(moccd->configure(set.params, in.info.person, error))) {
    state.SkipWithError(set.fits.empty() ? "no usable fit in this configuration" : error.c_str());
    return;
  }
  long usable = 0;
  for (auto _ : state) {
    for (const FitInput* fit : set.fits) {
      ImageView images[capacity::kMaxCameras];
      first_cameras(in.frames[static_cast<std::size_t>(fit->frame)], set.cameras, images);
      const MoccdResult& result = moccd->fit(in.rig, images, fit->prior_mean, fit->prior_cov);
      usable += result.usable() ? 1 : 0;
      benchmark::DoNotOptimize(result.mean.data());
    }
  }
  state.counters["fits"] = static_cast<double>(set.fits.size());
  state.counters["pixels"] = static_cast<double>(set.pixels);
  state.counters["evaluations"] = static_cast<double>(set.evaluations);
  state.counters["iterations"] = static_cast<double>(set.iterations);
  state.counters["replay_mismatches"] = static_cast<double>(set.replay_mismatches);
  state.counters["samples_per_camera"] = set.params.samples_per_camera;
  state.counters["cameras"] = set.cameras;
  // The replay that counted the pixels must have seen the same fits the timed loop ran.
  state.counters["usable_share"] =
      static_cast<double>(usable) / (static_cast<double>(state.iterations()) * set.fits.size());
}

MoccdParams fixed_window(MoccdParams p, int half_window) {
  p.min_half_window = half_window;
  p.max_half_window = half_window;
  return p;
}

MoccdParams fixed_iterations(MoccdParams p, int iterations) {
  p.min_iterations = iterations;
  p.max_iterations = iterations;
  return p;
}

// The default fit, as the tracker runs it.
void BM_MoccdFit(benchmark::State& state) {
  static const FitSet set = make_fit_set(MoccdParams{}, 3);
  run_fit_set(state, set);
}
BENCHMARK(BM_MoccdFit)->Unit(benchmark::kMillisecond);

// Default settings with the iterations fixed: 1 and 2 give one iteration as their difference.
void BM_MoccdFitIterations(benchmark::State& state) {
  static std::unique_ptr<FitSet> sets[8];
  const int n = static_cast<int>(state.range(0));
  if (!sets[n]) sets[n] = std::make_unique<FitSet>(make_fit_set(fixed_iterations(MoccdParams{}, n), 3));
  run_fit_set(state, *sets[n]);
}
BENCHMARK(BM_MoccdFitIterations)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);

// Cost against work, 4 iterations and a fixed window so the work is known exactly.
constexpr int kScaleIterations = 4;
constexpr int kScaleHalfWindow = 10;

void BM_MoccdScaleSamples(benchmark::State& state) {
  static std::unique_ptr<FitSet> sets[capacity::kMaxSamplePoints + 1];
  const int k = static_cast<int>(state.range(0));
  if (!sets[k]) {
    MoccdParams p = fixed_window(fixed_iterations(MoccdParams{}, kScaleIterations), kScaleHalfWindow);
    p.samples_per_camera = k;
    sets[k] = std::make_unique<FitSet>(make_fit_set(p, 3));
  }
  run_fit_set(state, *sets[k]);
}
BENCHMARK(BM_MoccdScaleSamples)->Arg(24)->Arg(48)->Arg(72)->Arg(96)->Unit(benchmark::kMillisecond);

void BM_MoccdScaleWindow(benchmark::State& state) {
  static std::unique_ptr<FitSet> sets[capacity::kMaxPixelsPerNormal];
  const int h = static_cast<int>(state.range(0));
  if (!sets[h]) {
    const MoccdParams p = fixed_window(fixed_iterations(MoccdParams{}, kScaleIterations), h);
    sets[h] = std::make_unique<FitSet>(make_fit_set(p, 3));
  }
  run_fit_set(state, *sets[h]);
  state.counters["pixels_per_normal"] = 2 * h + 1;
}
BENCHMARK(BM_MoccdScaleWindow)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond);

void BM_MoccdScaleCameras(benchmark::State& state) {
  static std::unique_ptr<FitSet> sets[capacity::kMaxCameras + 1];
  const int c = static_cast<int>(state.range(0));
  if (!sets[c]) {
    const MoccdParams p =
        fixed_window(fixed_iterations(MoccdParams{}, kScaleIterations), kScaleHalfWindow);
    sets[c] = std::make_unique<FitSet>(make_fit_set(p, c));
  }
  run_fit_set(state, *sets[c]);
}
BENCHMARK(BM_MoccdScaleCameras)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bench
}  // namespace moccd
