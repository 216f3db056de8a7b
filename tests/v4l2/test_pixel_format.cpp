// Each grey format's conversion into 16-bit samples, checked value by value against bytes laid
// out as the V4L2 documentation describes them.
#include <linux/videodev2.h>

#include <cstdint>
#include <vector>

#include "v4l2/pixel_format.hpp"

#include <CppUTest/TestHarness.h>

using moccd::ImageBuffer;
using moccd::hal::convert_grey;
using moccd::hal::find_grey_format;
using moccd::hal::GreyFormat;

namespace {

struct Image {
  std::vector<std::uint16_t> samples;
  ImageBuffer buffer;
  Image(int width, int height) : samples(static_cast<std::size_t>(width * height), 0xdead) {
    buffer.pixels = samples.data();
    buffer.width = width;
    buffer.height = height;
    buffer.stride = width;
    buffer.max_value = 0;
  }
};

const GreyFormat& format(std::uint32_t fourcc) {
  const GreyFormat* f = find_grey_format(fourcc);
  CHECK(f != nullptr);
  return *f;
}

}  // namespace

TEST_GROUP(PixelFormat){};

TEST(PixelFormat, GreyWidensEachByteAndSkipsRowPadding) {
  // 3x2 image, 4 bytes per line: the 4th byte of each row is padding.
  const std::vector<std::uint8_t> raw = {0, 127, 255, 9, 1, 2, 3, 9};
  Image out(3, 2);
  CHECK(convert_grey(format(V4L2_PIX_FMT_GREY), raw.data(), raw.size(), 4, out.buffer));
  const std::uint16_t expected[] = {0, 127, 255, 1, 2, 3};
  for (int i = 0; i < 6; ++i) LONGS_EQUAL(expected[i], out.samples[static_cast<std::size_t>(i)]);
  LONGS_EQUAL(255, out.buffer.max_value);
}

TEST(PixelFormat, Y10IsLittleEndianAndMasksPaddingBits) {
  // 0x03ff (full scale), 0x0201, and 0xfc05 whose upper 6 bits are padding: 0x0005.
  const std::vector<std::uint8_t> raw = {0xff, 0x03, 0x01, 0x02, 0x05, 0xfc};
  Image out(3, 1);
  CHECK(convert_grey(format(V4L2_PIX_FMT_Y10), raw.data(), raw.size(), 6, out.buffer));
  LONGS_EQUAL(1023, out.samples[0]);
  LONGS_EQUAL(0x0201, out.samples[1]);
  LONGS_EQUAL(5, out.samples[2]);
  LONGS_EQUAL(1023, out.buffer.max_value);
}

TEST(PixelFormat, Y12KeepsTwelveBits) {
  const std::vector<std::uint8_t> raw = {0xff, 0x0f, 0x34, 0xf2};
  Image out(2, 1);
  CHECK(convert_grey(format(V4L2_PIX_FMT_Y12), raw.data(), raw.size(), 4, out.buffer));
  LONGS_EQUAL(4095, out.samples[0]);
  LONGS_EQUAL(0x0234, out.samples[1]);
  LONGS_EQUAL(4095, out.buffer.max_value);
}

TEST(PixelFormat, Y16AndY16BigEndian) {
  const std::vector<std::uint8_t> raw = {0x34, 0x12, 0xff, 0xff};
  Image le(2, 1);
  CHECK(convert_grey(format(V4L2_PIX_FMT_Y16), raw.data(), raw.size(), 4, le.buffer));
  LONGS_EQUAL(0x1234, le.samples[0]);
  LONGS_EQUAL(65535, le.samples[1]);
  Image be(2, 1);
  CHECK(convert_grey(format(V4L2_PIX_FMT_Y16_BE), raw.data(), raw.size(), 4, be.buffer));
  LONGS_EQUAL(0x3412, be.samples[0]);
  LONGS_EQUAL(65535, be.buffer.max_value);
}

TEST(PixelFormat, Y10PackedUnpacksFourPixelsFromFiveBytes) {
  // Pixels 0x3ff, 0x000, 0x155, 0x2aa, then 0x001 and 0x3fe of a second, partial group.
  // High bytes: 0xff 0x00 0x55 0xaa; low bits: 11 00 01 10 -> 0b10'01'00'11 = 0x93.
  // Second group: 0x00 0xff, low bits 01 and 10 -> 0b10'01 = 0x09.
  const std::vector<std::uint8_t> raw = {0xff, 0x00, 0x55, 0xaa, 0x93, 0x00, 0xff, 0, 0, 0x09};
  Image out(6, 1);
  LONGS_EQUAL(10, moccd::hal::min_bytes_per_line(format(V4L2_PIX_FMT_Y10P), 6));
  CHECK(convert_grey(format(V4L2_PIX_FMT_Y10P), raw.data(), raw.size(), 10, out.buffer));
  const std::uint16_t expected[] = {0x3ff, 0x000, 0x155, 0x2aa, 0x001, 0x3fe};
  for (int i = 0; i < 6; ++i) LONGS_EQUAL(expected[i], out.samples[static_cast<std::size_t>(i)]);
}

TEST(PixelFormat, ColourBecomesItsLuma) {
  // White, pure red, pure green, pure blue: 255, (77 * 255 + 128) >> 8 = 77, 149, 29.
  const std::vector<std::uint8_t> rgb = {255, 255, 255, 255, 0, 0, 0, 255, 0, 0, 0, 255};
  Image out(4, 1);
  CHECK(convert_grey(format(V4L2_PIX_FMT_RGB24), rgb.data(), rgb.size(), 12, out.buffer));
  const std::uint16_t expected[] = {255, 77, 149, 29};
  for (int i = 0; i < 4; ++i) LONGS_EQUAL(expected[i], out.samples[static_cast<std::size_t>(i)]);
  // The same bytes read as BGR: blue first.
  Image bgr(4, 1);
  CHECK(convert_grey(format(V4L2_PIX_FMT_BGR24), rgb.data(), rgb.size(), 12, bgr.buffer));
  LONGS_EQUAL(29, bgr.samples[1]);
  LONGS_EQUAL(77, bgr.samples[3]);
  LONGS_EQUAL(255, bgr.buffer.max_value);
}

TEST(PixelFormat, RejectsShortBuffersAndShortLines) {
  const std::vector<std::uint8_t> raw(11, 0);
  Image out(3, 2);
  // Y16 3x2 needs 6 + 6 = 12 bytes with 6 bytes a line.
  CHECK_FALSE(convert_grey(format(V4L2_PIX_FMT_Y16), raw.data(), raw.size(), 6, out.buffer));
  CHECK_FALSE(convert_grey(format(V4L2_PIX_FMT_Y16), raw.data(), raw.size(), 5, out.buffer));
  // The last line needs no padding: 3 + 3 bytes of GREY with 4 a line fit in 7.
  CHECK(convert_grey(format(V4L2_PIX_FMT_GREY), raw.data(), 7, 4, out.buffer));
  LONGS_EQUAL(0, out.samples[5]);
}

TEST(PixelFormat, UnknownFourccIsNotAGreyFormat) {
  POINTERS_EQUAL(nullptr, find_grey_format(V4L2_PIX_FMT_YUYV));
  STRCMP_EQUAL("Y10P", moccd::hal::fourcc_text(V4L2_PIX_FMT_Y10P).text);
}
