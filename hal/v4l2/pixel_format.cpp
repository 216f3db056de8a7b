#include "v4l2/pixel_format.hpp"

#include <linux/videodev2.h>

namespace moccd {
namespace hal {
namespace {

// Deepest first: when the configuration leaves the choice open, keep the sensor's full range.
const GreyFormat kFormats[] = {
    {V4L2_PIX_FMT_Y16, "Y16", 65535, 16},     {V4L2_PIX_FMT_Y16_BE, "Y16_BE", 65535, 16},
    {V4L2_PIX_FMT_Y12, "Y12", 4095, 16},      {V4L2_PIX_FMT_Y10, "Y10", 1023, 16},
    {V4L2_PIX_FMT_Y10P, "Y10P", 1023, 10},    {V4L2_PIX_FMT_GREY, "GREY", 255, 8},
    // Colour as a last resort (test pipelines such as libcamera's vimc offer nothing else): luma.
    {V4L2_PIX_FMT_RGB24, "RGB24", 255, 24},   {V4L2_PIX_FMT_BGR24, "BGR24", 255, 24},
};
constexpr int kFormatCount = static_cast<int>(sizeof kFormats / sizeof kFormats[0]);

// ITU-R BT.601 luma in 8-bit integers; the weights add up to 256, so white stays 255.
std::uint16_t luma(unsigned r, unsigned g, unsigned b) {
  return static_cast<std::uint16_t>((77u * r + 150u * g + 29u * b + 128u) >> 8);
}

std::uint16_t little_endian(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

void convert_row(std::uint32_t fourcc, const std::uint8_t* in, std::uint16_t* out, int width,
                 std::uint16_t mask) {
  switch (fourcc) {
    case V4L2_PIX_FMT_GREY:
      for (int x = 0; x < width; ++x) out[x] = in[x];
      break;
    case V4L2_PIX_FMT_Y16_BE:
      for (int x = 0; x < width; ++x) {
        out[x] = static_cast<std::uint16_t>((in[2 * x] << 8) | in[2 * x + 1]);
      }
      break;
    case V4L2_PIX_FMT_RGB24:
      for (int x = 0; x < width; ++x) out[x] = luma(in[3 * x], in[3 * x + 1], in[3 * x + 2]);
      break;
    case V4L2_PIX_FMT_BGR24:
      for (int x = 0; x < width; ++x) out[x] = luma(in[3 * x + 2], in[3 * x + 1], in[3 * x]);
      break;
    case V4L2_PIX_FMT_Y10P:
      // MIPI RAW10: four pixels in five bytes, the high 8 bits each, then their low 2 bits.
      for (int x = 0; x < width; ++x) {
        const std::uint8_t* group = in + (x / 4) * 5;
        const int i = x % 4;
        out[x] = static_cast<std::uint16_t>((group[i] << 2) | ((group[4] >> (2 * i)) & 0x3));
      }
      break;
    default:
      // Y10, Y12, Y16: little-endian 16-bit words, the value in the low bits. Padding bits are
      // masked so a sample never exceeds max_value.
      for (int x = 0; x < width; ++x) {
        out[x] = static_cast<std::uint16_t>(little_endian(in + 2 * x) & mask);
      }
      break;
  }
}

}  // namespace

const GreyFormat* find_grey_format(std::uint32_t fourcc) {
  for (const GreyFormat& format : kFormats) {
    if (format.fourcc == fourcc) return &format;
  }
  return nullptr;
}

int grey_format_count() { return kFormatCount; }

const GreyFormat& grey_format(int index) { return kFormats[index]; }

std::size_t min_bytes_per_line(const GreyFormat& format, int width) {
  const std::size_t w = static_cast<std::size_t>(width);
  if (format.fourcc == V4L2_PIX_FMT_Y10P) return (w + 3) / 4 * 5;
  return w * static_cast<std::size_t>(format.bits_per_pixel / 8);
}

bool convert_grey(const GreyFormat& format, const std::uint8_t* raw, std::size_t raw_size,
                  std::size_t bytes_per_line, ImageBuffer& out) {
  if (out.pixels == nullptr || out.width < 1 || out.height < 1) return false;
  const std::size_t row_bytes = min_bytes_per_line(format, out.width);
  if (bytes_per_line < row_bytes) return false;
  const std::size_t needed = bytes_per_line * static_cast<std::size_t>(out.height - 1) + row_bytes;
  if (raw_size < needed) return false;
  for (int y = 0; y < out.height; ++y) {
    convert_row(format.fourcc, raw + bytes_per_line * static_cast<std::size_t>(y),
                out.pixels + static_cast<std::size_t>(out.stride) * static_cast<std::size_t>(y),
                out.width, format.max_value);
  }
  out.max_value = format.max_value;
  return true;
}

FourccText fourcc_text(std::uint32_t fourcc) {
  FourccText t{};
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xff);
    t.text[i] = (c >= 32 && c < 127) ? c : '?';
  }
  t.text[4] = '\0';
  return t;
}

}  // namespace hal
}  // namespace moccd
