// Frame time of the reference methods of the paper's comparison (src/reference) on the rendered
// sequence, one core each: the particle filter (10000 particles, its likelihood on one thread) and
// the 3D active contours with the three-filter bank. Each benchmark iteration is one frame, in
// sequence order from the coarse initial pose (init is outside the timing).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "bench_inputs.hpp"
#include "moccd/reference/active_contour_method.hpp"
#include "moccd/reference/particle_filter_method.hpp"

namespace moccd {
namespace bench {
namespace {

void track_frames(benchmark::State& state, TrackingMethod& method) {
  const Inputs& in = inputs();
  std::string error;
  const auto mask = static_cast<std::uint8_t>((1u << in.rig.camera_count) - 1u);
  if (!ok(method.init(in.rig, in.info.person, in.info.init, mask, error))) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::size_t f = 0;
  for (auto _ : state) {
    const Frame& frame = in.frames[f++ % in.frames.size()];
    TrackOutput out;
    method.step(frame.index, frame.timestamp_ns, frame.images, out);
    benchmark::DoNotOptimize(out.phi.data());
  }
}

void BM_ParticleFilterFrame(benchmark::State& state) {
  ParticleFilterParams params;
  params.threads = 1;
  auto method = make_particle_filter_method(params);
  track_frames(state, *method);
}
// Seconds a frame: a fixed number of frames instead of a minimum time.
BENCHMARK(BM_ParticleFilterFrame)->Iterations(6)->Unit(benchmark::kMillisecond);

void BM_ActiveContourFrame(benchmark::State& state) {
  auto method = make_active_contour_method(ActiveContourParams{});
  track_frames(state, *method);
}
BENCHMARK(BM_ActiveContourFrame)->Iterations(20)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bench
}  // namespace moccd
