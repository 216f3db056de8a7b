#include "moccd/hal/frozen_frame.hpp"

#include <cstddef>

namespace moccd {
namespace hal {
namespace {

constexpr std::uint64_t kFnvOffset = 0xCBF29CE484222325ULL;
constexpr std::uint64_t kFnvPrime = 0x100000001B3ULL;

std::uint64_t mix(std::uint64_t h, std::uint64_t v) { return (h ^ v) * kFnvPrime; }

}  // namespace

// Four samples to a 64-bit word and four independent lanes: one multiply per sample in a single
// chain took 0.56 ms for a VGA image (measured in the daemon), a tenth of a tracking step.
std::uint64_t image_hash(const ImageView& image) {
  constexpr int kLanes = 4;
  constexpr int kSamplesPerWord = 4;
  std::uint64_t lane[kLanes] = {kFnvOffset, kFnvOffset ^ 1, kFnvOffset ^ 2, kFnvOffset ^ 3};
  const int words = image.width / kSamplesPerWord;
  for (int y = 0; y < image.height; ++y) {
    const std::uint16_t* row = image.pixels + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.stride);
    for (int w = 0; w < words; ++w) {
      const std::uint16_t* s = row + kSamplesPerWord * w;
      const std::uint64_t word = static_cast<std::uint64_t>(s[0]) | static_cast<std::uint64_t>(s[1]) << 16 |
                                 static_cast<std::uint64_t>(s[2]) << 32 | static_cast<std::uint64_t>(s[3]) << 48;
      lane[w % kLanes] = mix(lane[w % kLanes], word);
    }
    for (int x = words * kSamplesPerWord; x < image.width; ++x) lane[0] = mix(lane[0], row[x]);
  }
  std::uint64_t h = kFnvOffset;
  h = mix(h, static_cast<std::uint64_t>(image.width));
  h = mix(h, static_cast<std::uint64_t>(image.height));
  h = mix(h, image.max_value);
  for (const std::uint64_t l : lane) h = mix(h, l);
  return h;
}

bool FrozenFrameDetector::repeated(int camera, const ImageView& image) {
  if (camera < 0 || camera >= capacity::kMaxCameras) return false;
  if (!image.valid()) {
    have_[camera] = false;
    return false;
  }
  const std::uint64_t h = image_hash(image);
  const bool same = have_[camera] && h == hash_[camera];
  hash_[camera] = h;
  have_[camera] = true;
  return same;
}

void FrozenFrameDetector::reset() {
  for (int c = 0; c < capacity::kMaxCameras; ++c) have_[c] = false;
}

}  // namespace hal
}  // namespace moccd
