// The grey-scale pixel formats the V4L2 backend accepts and their conversion into the tracker's
// 16-bit images (24-bit RGB is accepted last, as its luma). Conversions write into a pool image and
// never allocate.
#pragma once

#include <cstddef>
#include <cstdint>

#include "moccd/image.hpp"

namespace moccd {
namespace hal {

struct GreyFormat {
  std::uint32_t fourcc;
  const char* name;
  std::uint16_t max_value;  // full scale of the samples
  int bits_per_pixel;       // storage per pixel on the wire (10 for packed Y10P)
};

// The format with this fourcc, or nullptr when it is not a supported grey format.
const GreyFormat* find_grey_format(std::uint32_t fourcc);

// Supported formats in the order the backend prefers them when the configuration names none.
int grey_format_count();
const GreyFormat& grey_format(int index);

// Smallest bytes per line that can hold `width` pixels of `format`.
std::size_t min_bytes_per_line(const GreyFormat& format, int width);

// Converts one raw image (rows `bytes_per_line` apart) into `out` (its width and height), setting
// out.max_value. False when `raw_size` is too small for the image.
bool convert_grey(const GreyFormat& format, const std::uint8_t* raw, std::size_t raw_size,
                  std::size_t bytes_per_line, ImageBuffer& out);

// "Y10 " style text of a fourcc, for messages.
struct FourccText {
  char text[5];
};
FourccText fourcc_text(std::uint32_t fourcc);

}  // namespace hal
}  // namespace moccd
