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
