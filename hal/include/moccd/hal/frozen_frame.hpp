// A camera that repeats its last image (a stuck driver buffer, a sensor that stopped exposing but
// still signals frames) looks like a perfectly still scene, and the tracker would report a stale
// pose as current. Real sensors have read noise, so two consecutive frames of a working camera are
// never identical: an image equal to the camera's previous one means the camera is frozen, and its
// image is treated as not delivered. Compares a 64-bit hash of the samples; no heap.
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/image.hpp"

namespace moccd {
namespace hal {

class FrozenFrameDetector {
 public:
  // Whether `image` of `camera` repeats the camera's previous image. An invalid view (nothing
  // delivered) is not frozen and forgets the previous image.
  bool repeated(int camera, const ImageView& image);
  void reset();

 private:
  bool have_[capacity::kMaxCameras] = {};
  std::uint64_t hash_[capacity::kMaxCameras] = {};
};

// FNV-1a over the samples of the view, four to a word in four lanes (row by row, so a stride
// beyond the width is ignored), then the lanes, its size and max_value.
std::uint64_t image_hash(const ImageView& image);

}  // namespace hal
}  // namespace moccd
