#include "moccd/hal/frame_pool.hpp"

namespace moccd {
namespace hal {

Status FramePool::allocate(int camera_count, const int widths[], const int heights[],
                           Message& error) {
  if (camera_count < 1 || camera_count > capacity::kMaxCameras) {
    error.set("frame pool: %d cameras, capacity is 1 to %d", camera_count, capacity::kMaxCameras);
    return Status::kInvalidArgument;
  }
  std::size_t per_slot = 0;
  for (int c = 0; c < camera_count; ++c) {
    if (widths[c] < 1 || heights[c] < 1 || widths[c] > capacity::kMaxImageWidth ||
        heights[c] > capacity::kMaxImageHeight) {
      error.set("frame pool: camera %d is %dx%d, capacity is %dx%d", c, widths[c], heights[c],
                capacity::kMaxImageWidth, capacity::kMaxImageHeight);
      return Status::kInvalidArgument;
    }
    widths_[c] = widths[c];
    heights_[c] = heights[c];
    per_slot += static_cast<std::size_t>(widths[c]) * static_cast<std::size_t>(heights[c]);
  }
  camera_count_ = camera_count;
  const std::size_t samples = per_slot * capacity::kFramePoolSlots;
  storage_.reset(new std::uint16_t[samples]());
  bytes_ = samples * sizeof(std::uint16_t);
  std::size_t offset = 0;
  for (int s = 0; s < capacity::kFramePoolSlots; ++s) {
    borrowed_[s] = false;
    sets_[s] = FrameSet{};
    sets_[s].camera_count = camera_count;
    for (int c = 0; c < camera_count; ++c) {
      camera_offset_[s][c] = offset;
      ImageView& view = sets_[s].cameras[c].image;
      view.pixels = storage_.get() + offset;
      view.width = widths[c];
      view.height = heights[c];
      view.stride = widths[c];
      offset += static_cast<std::size_t>(widths[c]) * static_cast<std::size_t>(heights[c]);
    }
  }
  return Status::kOk;
}

FrameSet* FramePool::borrow() {
  for (int s = 0; s < capacity::kFramePoolSlots; ++s) {
    if (!borrowed_[s] && storage_) {
      borrowed_[s] = true;
      return &sets_[s];
    }
  }
  return nullptr;
}

void FramePool::give_back(const FrameSet* set) {
  const int s = slot_of(set);
  if (s >= 0) borrowed_[s] = false;
}

ImageBuffer FramePool::buffer(const FrameSet* set, int camera) const {
  ImageBuffer out;
  const int s = slot_of(set);
  if (s < 0 || camera < 0 || camera >= camera_count_) return out;
  out.pixels = storage_.get() + camera_offset_[s][camera];
  out.width = widths_[camera];
  out.height = heights_[camera];
  out.stride = widths_[camera];
  out.max_value = sets_[s].cameras[camera].image.max_value;
  return out;
}

int FramePool::free_slots() const {
  int n = 0;
  for (int s = 0; s < capacity::kFramePoolSlots; ++s) n += borrowed_[s] ? 0 : 1;
  return storage_ ? n : 0;
}

int FramePool::slot_of(const FrameSet* set) const {
  for (int s = 0; s < capacity::kFramePoolSlots; ++s) {
    if (set == &sets_[s]) return s;
  }
  return -1;
}

}  // namespace hal
}  // namespace moccd
