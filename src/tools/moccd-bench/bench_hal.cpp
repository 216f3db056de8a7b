// Read time of the file HAL: one frame set (a PGM per camera, parsed into the frame pool) acquired
// and released, replaying the rendered sequence in a loop as fast as possible. The files are in
// the page cache after the first pass, so this is parsing and copying, not the disk.
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_inputs.hpp"
#include "file/file_capture.hpp"

namespace moccd {
namespace bench {
namespace {

void BM_FileHalReadFrameSet(benchmark::State& state) {
  hal::FileCaptureConfig config;
  config.sequence_dir = inputs().sequence_dir;
  config.loop = true;
  auto capture = std::make_unique<hal::FileCapture>(config);
  if (!ok(capture->init_status()) || !ok(capture->start())) {
    state.SkipWithError(capture->last_error().c_str());
    return;
  }
  long present = 0;
  for (auto _ : state) {
    const hal::FrameSet* set = nullptr;
    if (!ok(capture->acquire(&set, 1000))) {
      state.SkipWithError(capture->last_error().c_str());
      break;
    }
    present += set->present_count();
    capture->release(set);
  }
  capture->stop();
  state.counters["cameras_per_set"] =
      static_cast<double>(present) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FileHalReadFrameSet)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bench
}  // namespace moccd
