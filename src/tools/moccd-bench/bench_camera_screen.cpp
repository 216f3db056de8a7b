// Time of the camera screen (hal/camera_screen.hpp), which the daemon runs on every frame set
// before the tracker: the frozen-frame hash reads every sample of every image, the structure check
// stops at the first tile with structure. Two cases: the rendered sequence's sets in turn (the
// usual cost), and sets of three noise images (the worst: no tile has structure, so every tile is
// read, and the tracker then gets no camera at all).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "bench_inputs.hpp"
#include "file/fault_plan.hpp"
#include "moccd/hal/camera_screen.hpp"

namespace moccd {
namespace bench {
namespace {

constexpr int kNoiseSets = 2;  // alternated, so that no image repeats its camera's previous one

hal::FrameSet frame_set(const ImageView* images, int cameras, std::uint64_t index) {
  hal::FrameSet set;
  set.frame_index = index;
  set.camera_count = cameras;
  for (int c = 0; c < cameras; ++c) {
    set.cameras[c].present = images[c].valid();
    set.cameras[c].image = images[c];
  }
  return set;
}

void BM_CameraScreen(benchmark::State& state) {
  const Inputs& in = inputs();
  const bool noise = state.range(0) == 1;
  const int cameras = in.rig.camera_count;
  const int width = in.frames.front().images[0].width;
  const int height = in.frames.front().images[0].height;

  std::vector<std::uint16_t> noise_pixels[kNoiseSets][capacity::kMaxCameras];
  ImageView noise_images[kNoiseSets][capacity::kMaxCameras];
  std::uint64_t seed = 1;  // fixed; the generator of the file HAL's noise faults
  for (int s = 0; s < kNoiseSets; ++s) {
    for (int c = 0; c < cameras; ++c) {
      std::vector<std::uint16_t>& pixels = noise_pixels[s][c];
      pixels.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
      for (std::uint16_t& p : pixels) p = static_cast<std::uint16_t>(hal::splitmix64(seed) & 0xFF);
      noise_images[s][c] = ImageView{pixels.data(), width, height, width, 255};
    }
  }

  hal::CameraScreen screen(hal::CameraScreenConfig{}, 0);
  hal::ScreenedSet out;
  std::uint64_t index = 0;
  long kept = 0;
  for (auto _ : state) {
    const ImageView* images = noise ? noise_images[index % kNoiseSets]
                                    : in.frames[index % in.frames.size()].images;
    const hal::FrameSet set = frame_set(images, cameras, index);
    screen.screen(set, out);
    benchmark::DoNotOptimize(out);
    kept += out.kept;
    ++index;
  }
  state.counters["cameras_kept"] = static_cast<double>(kept) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CameraScreen)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bench
}  // namespace moccd
