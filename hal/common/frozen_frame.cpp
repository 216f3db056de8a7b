#include "moccd/hal/frozen_frame.hpp"

#include <cstddef>

namespace moccd {
namespace hal {
namespace {

constexpr std::uint64_t kFnvOffset = 0xCBF29CE484222325ULL;
constexpr std::uint64_t kFnvPrime = 0x100000001B3ULL;

std::uint64_t mix(std::uint64_t h, std::uint64_t v) { return (h ^ v) * kFnvPrime; }

}  // namespace

std::uint64_t image_hash(const ImageView& image) {
  std::uint64_t h = kFnvOffset;
  h = mix(h, static_cast<std::uint64_t>(image.width));
  h = mix(h, static_cast<std::uint64_t>(image.height));
  h = mix(h, image.max_value);
  for (int y = 0; y < image.height; ++y) {
    const std::uint16_t* row = image.pixels + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.stride);
    for (int x = 0; x < image.width; ++x) h = mix(h, row[x]);
  }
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
