// The frozen-camera check: an image equal to the camera's previous one is a repeat; one changed
// sample is not; cameras are independent; a missing image forgets the previous one.
#include <cstdint>
#include <vector>

#include "moccd/hal/frozen_frame.hpp"

#include <CppUTest/TestHarness.h>

using moccd::ImageView;
using moccd::hal::FrozenFrameDetector;

TEST_GROUP(FrozenFrame) {
  std::vector<std::uint16_t> a = std::vector<std::uint16_t>(64 * 48, 80);
  std::vector<std::uint16_t> b = std::vector<std::uint16_t>(64 * 48, 80);
  ImageView view(const std::vector<std::uint16_t>& p) { return ImageView{p.data(), 64, 48, 64, 255}; }
};

TEST(FrozenFrame, ARepeatedImageIsFrozenAChangedSampleIsNot) {
  FrozenFrameDetector d;
  CHECK_FALSE(d.repeated(0, view(a)));
  CHECK_TRUE(d.repeated(0, view(b)));  // same samples in other storage: still a repeat
  b[64 * 47 + 63] = 81;                // the last sample differs
  CHECK_FALSE(d.repeated(0, view(b)));
  CHECK_TRUE(d.repeated(0, view(b)));
}

TEST(FrozenFrame, CamerasAreIndependentAndAGapForgets) {
  FrozenFrameDetector d;
  CHECK_FALSE(d.repeated(0, view(a)));
  CHECK_FALSE(d.repeated(1, view(a)));  // camera 1 has no previous image
  CHECK_FALSE(d.repeated(1, ImageView{}));
  CHECK_FALSE(d.repeated(1, view(a)));  // after a gap there is nothing to repeat
  CHECK_TRUE(d.repeated(0, view(a)));
  CHECK_FALSE(d.repeated(5, view(a)));  // out of range: never frozen
}

TEST(FrozenFrame, MaxValueAndSizeCount) {
  FrozenFrameDetector d;
  CHECK_FALSE(d.repeated(0, view(a)));
  CHECK_FALSE(d.repeated(0, ImageView{a.data(), 64, 48, 64, 1023}));
  CHECK_FALSE(d.repeated(0, ImageView{a.data(), 48, 64, 48, 1023}));
}

// Every sample position counts, whichever lane and word it falls in, and so does its order.
TEST(FrozenFrame, EverySampleAndItsPlaceCount) {
  std::vector<std::uint16_t> c(67 * 5, 7);  // a width that is not a multiple of four
  const ImageView image{c.data(), 67, 5, 67, 255};
  const std::uint64_t base = moccd::hal::image_hash(image);
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i] = 8;
    CHECK_TEXT(moccd::hal::image_hash(image) != base, "one changed sample changes the hash");
    c[i] = 7;
  }
  c[0] = 1;
  c[1] = 2;
  const std::uint64_t ordered = moccd::hal::image_hash(image);
  c[0] = 2;
  c[1] = 1;
  CHECK_TRUE(moccd::hal::image_hash(image) != ordered);
}
