// The camera screen (hal/camera_screen.hpp) and its two new checks: the image-structure test
// (i.i.d. noise and constant images have none, a rendered view and a weak edge in noise have it)
// and the skew test (the camera stamped apart from the others is left out, the rest kept).
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "moccd/hal/camera_screen.hpp"
#include "synthetic_views.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::hal;

namespace {

// The pairing tolerance of a 25 fps source: half its 40 ms frame interval.
constexpr std::uint64_t kTolerance25FpsNs = 20000000;

struct TestImage {
  std::vector<std::uint16_t> pixels;
  ImageView view;
  TestImage(int w, int h, std::uint16_t max_value = 255)
      : pixels(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0),
        view{pixels.data(), w, h, w, max_value} {}
  void set(int x, int y, double v) {
    const double clamped = v < 0 ? 0 : (v > view.max_value ? view.max_value : v);
    pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(view.width) + static_cast<std::size_t>(x)] =
        static_cast<std::uint16_t>(std::lround(clamped));
  }
};

// Uniform i.i.d. noise over 0..max_value, as the file HAL's noise fault makes it.
void fill_uniform_noise(TestImage& image, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<int> sample(0, image.view.max_value);
  for (std::uint16_t& p : image.pixels) p = static_cast<std::uint16_t>(sample(random));
}

// A flat grey with Gaussian read noise of `sigma` and, from column `edge_x` on, `step` brighter.
void fill_edge_in_noise(TestImage& image, double step, double sigma, int edge_x, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0, sigma);
  for (int y = 0; y < image.view.height; ++y)
    for (int x = 0; x < image.view.width; ++x) image.set(x, y, 100 + (x >= edge_x ? step : 0) + noise(random));
}

}  // namespace

TEST_GROUP(ImageStructure){};

TEST(ImageStructure, UniformNoiseHasNone) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    TestImage image(640, 480);
    fill_uniform_noise(image, seed);
    const double r = max_tile_correlation(image.view);
    CHECK_TEXT(std::fabs(r) < 0.2, "i.i.d. noise: the largest of 300 tile correlations near 0");
    CHECK_FALSE(has_structure(image.view, kDefaultMinTileCorrelation));
  }
  TestImage deep(160, 120, 4095);  // 12-bit samples
  fill_uniform_noise(deep, 9);
  CHECK_FALSE(has_structure(deep.view, kDefaultMinTileCorrelation));
}

TEST(ImageStructure, ConstantImagesHaveNone) {
  TestImage black(640, 480);
  DOUBLES_EQUAL(0, max_tile_correlation(black.view), 0);
  CHECK_FALSE(has_structure(black.view, kDefaultMinTileCorrelation));
  TestImage saturated(640, 480);
  for (std::uint16_t& p : saturated.pixels) p = 255;
  CHECK_FALSE(has_structure(saturated.view, kDefaultMinTileCorrelation));
  CHECK_FALSE(has_structure(ImageView{}, kDefaultMinTileCorrelation));
  TestImage one_pixel(1, 1);
  CHECK_FALSE(has_structure(one_pixel.view, kDefaultMinTileCorrelation));
}

TEST(ImageStructure, RenderedViewsHaveIt) {
  const Rig rig = test::make_test_rig(3);
  test::SyntheticViews views;
  test::ViewStyle style;
  test::render_silhouettes(rig, test::test_person(), test::test_phi(), style, views);
  for (int c = 0; c < 3; ++c) {
    CHECK(max_tile_correlation(views.views[c]) > 0.9);
    CHECK_TRUE(has_structure(views.views[c], kDefaultMinTileCorrelation));
  }
}

TEST(ImageStructure, AnEdgeOfThreeNoiseSigmasInOneTileIsEnough) {
  // Flat and noisy everywhere but one edge, in the middle of the tile at (96..128): the one tile
  // has structure, as the threshold's reasoning says.
  TestImage weak(640, 480);
  fill_edge_in_noise(weak, 12, 4, 112, 5);
  CHECK_TRUE(has_structure(weak.view, kDefaultMinTileCorrelation));
  // The same image without the edge: read noise only, nothing to see.
  TestImage flat(640, 480);
  fill_edge_in_noise(flat, 0, 4, 112, 5);
  CHECK_FALSE(has_structure(flat.view, kDefaultMinTileCorrelation));
}

TEST(ImageStructure, SizesThatAreNoMultipleOfTheTile) {
  TestImage odd(70, 50);
  fill_edge_in_noise(odd, 60, 2, 60, 3);  // the edge lies in the last, wider column of tiles
  CHECK_TRUE(has_structure(odd.view, kDefaultMinTileCorrelation));
  TestImage small(20, 10);  // one tile of the whole image
  fill_edge_in_noise(small, 60, 2, 10, 4);
  CHECK_TRUE(has_structure(small.view, kDefaultMinTileCorrelation));
  fill_uniform_noise(small, 4);
  CHECK_FALSE(has_structure(small.view, kDefaultMinTileCorrelation));
}

TEST(ImageStructure, TheEarlyExitAgreesWithTheFullScan) {
  TestImage image(200, 130);
  for (int step = 0; step <= 40; step += 4) {
    fill_edge_in_noise(image, step, 5, 150, static_cast<std::uint64_t>(step) + 11);
    const double r = max_tile_correlation(image.view);
    for (const double threshold : {0.2, 0.5, 0.8})
      CHECK_EQUAL(r >= threshold, has_structure(image.view, threshold));
  }
}

TEST_GROUP(FrameSkew) {
  FrameSet set;
  void setup() override {
    set.camera_count = 3;
    for (int c = 0; c < 3; ++c) {
      set.cameras[c].present = true;
      set.cameras[c].timestamp_ns = 1000000000ull + 5000ull * static_cast<std::uint64_t>(c);
    }
  }
};

TEST(FrameSkew, ASetWithinTheToleranceKeepsEveryCamera) {
  const SimultaneousCameras s = simultaneous_cameras(set, kTolerance25FpsNs);
  UNSIGNED_LONGS_EQUAL(0x7, s.mask);
  UNSIGNED_LONGLONGS_EQUAL(1000000000ull, s.timestamp_ns);
}

TEST(FrameSkew, TheLateCameraIsLeftOut) {
  set.cameras[1].timestamp_ns += 30000000;
  const SimultaneousCameras s = simultaneous_cameras(set, kTolerance25FpsNs);
  UNSIGNED_LONGS_EQUAL(0x5, s.mask);
  UNSIGNED_LONGLONGS_EQUAL(1000000000ull, s.timestamp_ns);
}

TEST(FrameSkew, TheEarlyCameraIsLeftOutAndTheSetTakesTheOthersTime) {
  set.cameras[0].timestamp_ns -= 30000000;
  const SimultaneousCameras s = simultaneous_cameras(set, kTolerance25FpsNs);
  UNSIGNED_LONGS_EQUAL(0x6, s.mask);
  UNSIGNED_LONGLONGS_EQUAL(1000005000ull, s.timestamp_ns);
}

TEST(FrameSkew, TheToleranceItselfIsWithinAndTwoApartKeepTheEarlier) {
  set.cameras[2].present = false;
  set.cameras[1].timestamp_ns = set.cameras[0].timestamp_ns + kTolerance25FpsNs;
  UNSIGNED_LONGS_EQUAL(0x3, simultaneous_cameras(set, kTolerance25FpsNs).mask);
  set.cameras[1].timestamp_ns += 1;
  UNSIGNED_LONGS_EQUAL(0x1, simultaneous_cameras(set, kTolerance25FpsNs).mask);
  set.cameras[0].timestamp_ns += 3 * kTolerance25FpsNs;  // now camera 1 is the earlier one
  UNSIGNED_LONGS_EQUAL(0x2, simultaneous_cameras(set, kTolerance25FpsNs).mask);
}

TEST(FrameSkew, NothingPresentKeepsNothing) {
  for (int c = 0; c < 3; ++c) set.cameras[c].present = false;
  UNSIGNED_LONGS_EQUAL(0, simultaneous_cameras(set, kTolerance25FpsNs).mask);
}

TEST_GROUP(CameraScreen) {
  test::SyntheticViews views;
  TestImage noise{640, 480};
  FrameSet set;
  void setup() override {
    const Rig rig = test::make_test_rig(3);
    test::ViewStyle style;
    test::render_silhouettes(rig, test::test_person(), test::test_phi(), style, views);
    fill_uniform_noise(noise, 21);
    set.camera_count = 3;
    for (int c = 0; c < 3; ++c) {
      set.cameras[c].present = true;
      set.cameras[c].image = views.views[c];
      set.cameras[c].timestamp_ns = 2000000000ull + 1000ull * static_cast<std::uint64_t>(c);
    }
    set.timestamp_ns = 2000000000ull;
  }
};

TEST(CameraScreen, EachCheckLeavesOutItsCameraAndKeepsTheRest) {
  CameraScreen screen(CameraScreenConfig{}, kTolerance25FpsNs);
  ScreenedSet out;
  screen.screen(set, out);
  LONGS_EQUAL(3, out.kept);
  for (int c = 0; c < 3; ++c) CHECK_TRUE(out.images[c].valid());

  // Next set: camera 0 repeats its image, camera 1 is noise, camera 2 is stamped 30 ms late.
  test::SyntheticViews moved;
  test::ViewStyle style;
  style.seed = 2;  // other noise: not a repeat
  test::render_silhouettes(test::make_test_rig(3), test::test_person(), test::test_phi(), style, moved);
  set.cameras[1].image = noise.view;
  set.cameras[2].image = moved.views[2];
  set.cameras[2].timestamp_ns += 30000000;
  screen.screen(set, out);
  LONGS_EQUAL(0, out.kept);
  LONGS_EQUAL(1, out.frozen);
  LONGS_EQUAL(1, out.unstructured);
  LONGS_EQUAL(1, out.skewed);
  for (int c = 0; c < 3; ++c) CHECK_FALSE(out.images[c].valid());
  // The window of two (cameras 0 and 1) wins over camera 2 alone: the set's time is camera 0's.
  UNSIGNED_LONGLONGS_EQUAL(2000000000ull, out.timestamp_ns);
}

TEST(CameraScreen, ChecksSwitchedOffKeepEverything) {
  CameraScreenConfig config;
  config.detect_frozen = false;
  config.min_tile_correlation = 0;
  config.max_skew_ns = UINT64_MAX;
  CameraScreen screen(config, kTolerance25FpsNs);
  ScreenedSet out;
  set.cameras[1].image = noise.view;
  set.cameras[2].timestamp_ns += 30000000;
  screen.screen(set, out);
  screen.screen(set, out);  // a repeat
  LONGS_EQUAL(3, out.kept);
}

TEST(CameraScreen, AMissingCameraIsNeitherCountedNorKept) {
  CameraScreen screen(CameraScreenConfig{}, kTolerance25FpsNs);
  ScreenedSet out;
  set.cameras[1].present = false;
  screen.screen(set, out);
  LONGS_EQUAL(2, out.kept);
  CHECK_FALSE(out.images[1].valid());
  LONGS_EQUAL(0, out.skewed + out.frozen + out.unstructured);
}

// At 5 fps a free-running camera that reconnected out of phase is paired up to 100 ms (half the
// 200 ms interval) from the others. The default screen follows that pairing and keeps a camera
// 60 ms apart in every set; the former fixed 20 ms left it out of every set for good.
TEST(CameraScreen, ByDefaultTheToleranceFollowsThePairingAt5Fps) {
  const std::uint64_t pairing_ns = pairing_tolerance_for(0, 200000000);
  CameraScreen screen(CameraScreenConfig{}, pairing_ns);
  UNSIGNED_LONGLONGS_EQUAL(100000000, screen.config().max_skew_ns);
  CameraScreenConfig fixed;
  fixed.max_skew_ns = 20000000;
  CameraScreen fixed_screen(fixed, pairing_ns);
  UNSIGNED_LONGLONGS_EQUAL(20000000, fixed_screen.config().max_skew_ns);
  test::ViewStyle style;
  for (int frame = 0; frame < 4; ++frame) {
    test::SyntheticViews frame_views;
    style.seed = 10u + static_cast<std::uint32_t>(frame);  // new sensor noise: no repeats
    test::render_silhouettes(test::make_test_rig(3), test::test_person(), test::test_phi(), style, frame_views);
    for (int c = 0; c < 3; ++c) {
      set.cameras[c].image = frame_views.views[c];
      set.cameras[c].timestamp_ns = 200000000ull * static_cast<std::uint64_t>(frame + 1);
    }
    set.cameras[1].timestamp_ns += 60000000;  // camera 1 reopened 60 ms out of phase
    ScreenedSet out;
    screen.screen(set, out);
    LONGS_EQUAL(3, out.kept);
    LONGS_EQUAL(0, out.skewed);
    UNSIGNED_LONGLONGS_EQUAL(set.cameras[0].timestamp_ns, out.timestamp_ns);
    fixed_screen.screen(set, out);
    LONGS_EQUAL(2, out.kept);
    LONGS_EQUAL(1, out.skewed);
    CHECK_FALSE(out.images[1].valid());
  }
}
