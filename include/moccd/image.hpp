// Grey-scale images as the tracker sees them: 16-bit samples with a declared maximum, so 8-bit
// PGM, GREY, Y10, Y12 and Y16 all arrive as one type. Storage is owned elsewhere (a frame pool);
// an ImageView only borrows it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace moccd {

struct ImageView {
  const std::uint16_t* pixels = nullptr;
  int width = 0;
  int height = 0;
  int stride = 0;                 // samples from one row to the next
  std::uint16_t max_value = 255;  // full scale: 255 for 8-bit data, 1023 for Y10, 65535 for Y16

  bool valid() const { return pixels != nullptr && width > 0 && height > 0 && stride >= width; }
  std::uint16_t at(int x, int y) const {
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(stride) +
                  static_cast<std::size_t>(x)];
  }
};

// Writable counterpart, for whoever fills a pool slot.
struct ImageBuffer {
  std::uint16_t* pixels = nullptr;
  int width = 0;
  int height = 0;
  int stride = 0;
  std::uint16_t max_value = 255;

  ImageView view() const { return ImageView{pixels, width, height, stride, max_value}; }
  std::uint16_t& at(int x, int y) {
    return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(stride) +
                  static_cast<std::size_t>(x)];
  }
};

}  // namespace moccd
