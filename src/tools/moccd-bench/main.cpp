// moccd-bench --sequence=DIR [--frames=N] [Google Benchmark flags]
// Loads up to N frame sets (default 30) of the rendered sequence DIR, records the tracker's fit
// inputs, reports the working memory in the benchmark context, and runs the benchmarks.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bench_inputs.hpp"
#include "file/file_capture.hpp"
#include "moccd/gaussian_table.hpp"
#include "moccd/tracker.hpp"

namespace {

using namespace moccd;

void add_memory_context(const bench::Inputs& in) {
  const auto add = [](const char* key, std::size_t value) {
    benchmark::AddCustomContext(key, std::to_string(value));
  };
  add("sizeof_tracker", sizeof(Tracker));
  add("sizeof_moccd", sizeof(Moccd));
  add("sizeof_gaussian_table", sizeof(GaussianTable));
  add("sizeof_file_capture", sizeof(hal::FileCapture));
  add("frame_pool_capacity_bytes", static_cast<std::size_t>(capacity::kFramePoolSlots) *
                                       capacity::kMaxCameras * capacity::kMaxImagePixels *
                                       sizeof(std::uint16_t));
  // The pool as FramePool::allocate sizes it for this sequence: every slot holds every camera's
  // image at its resolution in 16-bit samples.
  std::size_t pixels = 0;
  for (int c = 0; c < in.rig.camera_count; ++c) {
    pixels += static_cast<std::size_t>(in.frames[0].images[c].width) *
              static_cast<std::size_t>(in.frames[0].images[c].height);
  }
  const std::size_t pool = static_cast<std::size_t>(capacity::kFramePoolSlots) * pixels *
                           sizeof(std::uint16_t);
  add("frame_pool_bytes_this_sequence", pool);
  const MoccdParams defaults;
  add("moccd_max_iterations", static_cast<std::size_t>(defaults.max_iterations));
  add("moccd_samples_per_camera", static_cast<std::size_t>(defaults.samples_per_camera));
  add("moccd_max_half_window", static_cast<std::size_t>(defaults.max_half_window));
  add("bench_frames", in.frames.size());
  add("bench_fit_inputs", in.fits.size());
  benchmark::AddCustomContext("bench_sequence", in.sequence_dir);
}

}  // namespace

int main(int argc, char** argv) {
  std::string sequence;
  int frames = 30;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--sequence=", 11) == 0) {
      sequence = argv[i] + 11;
    } else if (std::strncmp(argv[i], "--frames=", 9) == 0) {
      frames = std::atoi(argv[i] + 9);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int rest_count = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_count, rest.data());
  if (sequence.empty() || frames < 2) {
    std::fprintf(stderr,
                 "usage: moccd-bench --sequence=DIR [--frames=N] [--benchmark_...]\n"
                 "  DIR: a rendered sequence (moccd-render --out OUT --suite short --sequence NAME)\n");
    return 2;
  }
  auto in = std::make_unique<bench::Inputs>();
  std::string error;
  if (!bench::load_inputs(sequence, frames, *in, error)) {
    std::fprintf(stderr, "moccd-bench: %s\n", error.c_str());
    return 1;
  }
  bench::set_inputs(in.get());
  add_memory_context(*in);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
