// Fixed pool of frame sets and their pixel storage, shared by every capture backend. The storage is
// allocated once by allocate(); borrow() and give_back() never allocate.
#pragma once

#include <cstdint>
#include <memory>

#include "moccd/capacity.hpp"
#include "moccd/hal/capture.hpp"

namespace moccd {
namespace hal {

class FramePool {
 public:
  // Sizes the pool for camera_count cameras of the given resolutions (each within the capacity).
  Status allocate(int camera_count, const int widths[], const int heights[], Message& error);

  // A free slot to fill, or nullptr when every slot is borrowed.
  FrameSet* borrow();
  void give_back(const FrameSet* set);

  // Writable image of camera c in a borrowed slot.
  ImageBuffer buffer(const FrameSet* set, int camera) const;

  int free_slots() const;
  std::size_t bytes() const { return bytes_; }

 private:
  int slot_of(const FrameSet* set) const;

  FrameSet sets_[capacity::kFramePoolSlots];
  bool borrowed_[capacity::kFramePoolSlots] = {};
  std::unique_ptr<std::uint16_t[]> storage_;
  std::size_t camera_offset_[capacity::kFramePoolSlots][capacity::kMaxCameras] = {};
  int widths_[capacity::kMaxCameras] = {};
  int heights_[capacity::kMaxCameras] = {};
  int camera_count_ = 0;
  std::size_t bytes_ = 0;
};

}  // namespace hal
}  // namespace moccd
