// The renderer against the files it writes: determinism, the ground truth re-projected through the
// written rig.yaml onto the rendered limb (label masks), the ground truth against the limb model's
// convention, the coarse initialisation, and a replay of the result through the file HAL.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "file/file_capture.hpp"
#include "heap_counter.hpp"
#include "moccd/io/rig_io.hpp"
#include "moccd/io/sequence.hpp"
#include "moccd/limb_model.hpp"
#include "render/actor.hpp"
#include "render/persons.hpp"
#include "render/benchmark_suite.hpp"
#include "render/sequence_renderer.hpp"

#include <CppUTest/TestHarness.h>
#include <CppUTest/MemoryLeakDetector.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>

using moccd::GroundTruthRow;
using moccd::Rig;
using moccd::SequenceInfo;
using moccd::Status;
using moccd::Vec2;
using moccd::Vec3;
using moccd::render::HandConfiguration;
using moccd::render::MotionKind;
using moccd::render::SequenceSpec;
using moccd::render::suite_by_name;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Removes the rendered folders when the test binary ends.
struct TempFolders {
  std::vector<std::string> paths;
  ~TempFolders() {
    std::error_code ignored;
    for (const std::string& p : paths) std::filesystem::remove_all(p, ignored);
  }
};
TempFolders temp_folders = [] {
  TempFolders t;
  t.paths.reserve(8);
  return t;
}();

// A fresh folder; `remember` ones are removed at exit (the others by the test that made them).
std::string temp_dir(const char* tag, bool remember) {
  std::string path = std::string("/tmp/moccd_render_test_") + std::to_string(::getpid()) + "_" + tag;
  std::filesystem::remove_all(path);
  if (remember) temp_folders.paths.push_back(path);
  return path;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

SequenceSpec small_spec(HandConfiguration configuration, MotionKind motion, int person, double distance) {
  SequenceSpec spec;
  spec.name = "test";
  spec.configuration = configuration;
  spec.motion = motion;
  spec.person = person;
  spec.distance = distance;
  spec.frames = 3;
  spec.fps = 4;  // frames far apart in time: three quite different poses
  spec.seed = 77;
  spec.resolution_scale = 0.5;
  spec.labels = true;
  spec.threads = 2;
  return spec;
}

// The renderer's first use of OpenCV and yaml-cpp keeps static tables; rendered once in the first
// test's setup, whose allocations are then excused from CppUTest's per-test leak check. Not at
// static initialisation: every run of the binary would render, the build's listing of the groups
// (-lg) too, which takes minutes in the sanitizer build.
struct Rendered {
  std::string dir;
  bool ok = false;
};
Rendered render_once(const char* tag, const SequenceSpec& spec, bool remember = true) {
  Rendered r;
  r.dir = temp_dir(tag, remember);
  std::string error;
  r.ok = moccd::ok(moccd::render::render_sequence(spec, r.dir, nullptr, error));
  if (!r.ok) std::fprintf(stderr, "render failed: %s\n", error.c_str());
  return r;
}

const Rendered& fist_sequence() {
  static const Rendered r = render_once("fist", small_spec(HandConfiguration::kFist, MotionKind::kScrew, 0, 0.9));
  return r;
}
const Rendered& pointing_sequence() {
  static const Rendered r =
      render_once("pointing", small_spec(HandConfiguration::kPointing, MotionKind::kPointing, 2, 1.6));
  return r;
}
const Rendered& cup_sequence() {
  static const Rendered r = render_once("cup", small_spec(HandConfiguration::kCup, MotionKind::kDepth, 3, 1.2));
  return r;
}
// yaml-cpp keeps tables built on first use: a first read here, not inside a test.
bool warm_up_yaml(const std::string& dir) {
  SequenceInfo info;
  Rig rig;
  std::vector<GroundTruthRow> truth;
  std::string error;
  return moccd::ok(moccd::load_sequence(dir, info, rig, error)) && moccd::ok(moccd::load_ground_truth(dir, truth, error));
}
bool warm_up() {
  static const bool warm =
      fist_sequence().ok && pointing_sequence().ok && cup_sequence().ok && warm_up_yaml(cup_sequence().dir);
  return warm;
}

struct Loaded {
  SequenceInfo info;
  Rig rig;
  std::vector<GroundTruthRow> truth;
};

Loaded load(const std::string& dir) {
  Loaded l;
  std::string error;
  CHECK_TEXT(moccd::ok(moccd::load_sequence(dir, l.info, l.rig, error)), error.c_str());
  CHECK_TEXT(moccd::ok(moccd::load_ground_truth(dir, l.truth, error)), error.c_str());
  return l;
}

// Labels found within `radius` pixels of a point (bit k set: label k seen).
unsigned labels_near(const cv::Mat& labels, const Vec2& p, double radius) {
  unsigned seen = 0;
  for (int y = static_cast<int>(std::floor(p.y() - radius)); y <= static_cast<int>(std::ceil(p.y() + radius)); ++y) {
    for (int x = static_cast<int>(std::floor(p.x() - radius)); x <= static_cast<int>(std::ceil(p.x() + radius)); ++x) {
      if (x < 0 || y < 0 || x >= labels.cols || y >= labels.rows) continue;
      if ((x - p.x()) * (x - p.x()) + (y - p.y()) * (y - p.y()) > radius * radius) continue;
      seen |= 1u << labels.at<unsigned char>(y, x);
    }
  }
  return seen;
}

constexpr unsigned kArm = (1u << moccd::render::kLabelUpperArm) | (1u << moccd::render::kLabelForearm) |
                          (1u << moccd::render::kLabelHand);
constexpr unsigned kForearmOrHand = (1u << moccd::render::kLabelForearm) | (1u << moccd::render::kLabelHand);
constexpr unsigned kHand = 1u << moccd::render::kLabelHand;

// Projects the ground truth through the written rig and counts the points that land on the limb.
// p1 (elbow) must be on the arm, p2 (wrist) on the forearm or hand, p3 (a point of the hand's
// surface) on the hand: within 1.5 pixels, the half width of an antialiased outline.
int check_truth_on_limb(const std::string& dir, const Vec3& offset, int* checked) {
  const Loaded l = load(dir);
  int on_limb = 0;
  *checked = 0;
  for (const GroundTruthRow& row : l.truth) {
    for (int c = 0; c < l.rig.camera_count; ++c) {
      char name[64];
      moccd::frame_image_path("/labels", c, row.frame, name, sizeof name);
      const cv::Mat labels = cv::imread(dir + name, cv::IMREAD_UNCHANGED);
      CHECK_TEXT(!labels.empty(), name);
      const Vec3 points[3] = {row.points.p1 + offset, row.points.p2 + offset, row.points.p3 + offset};
      const unsigned wanted[3] = {kArm, kForearmOrHand, kHand};
      for (int k = 0; k < 3; ++k) {
        Vec2 pixel;
        CHECK_TRUE(l.rig.cameras[c].project(points[k], &pixel) == moccd::Projection::kOk);
        ++*checked;
        if (labels_near(labels, pixel, 1.5) & wanted[k]) ++on_limb;
      }
    }
  }
  return on_limb;
}

}  // namespace

TEST_GROUP(Renderer) {
  void setup() override {
    static bool first = true;
    if (first) {
      first = false;
      warm_up();
      // What the warm-up keeps lives until exit: not a leak of the test that happens to run first.
      MemoryLeakWarningPlugin::getGlobalDetector()->markCheckingPeriodLeaksAsNonCheckingPeriod();
    }
    CHECK_TRUE(warm_up());
  }
};

TEST(Renderer, GroundTruthReprojectsOntoTheRenderedLimbInEveryView) {
  for (const Rendered* r : {&fist_sequence(), &pointing_sequence(), &cup_sequence()}) {
    int checked = 0;
    const int on_limb = check_truth_on_limb(r->dir, Vec3::Zero(), &checked);
    LONGS_EQUAL(3 * 3 * 3, checked);  // 3 frames x 3 cameras x 3 points
    LONGS_EQUAL(checked, on_limb);
  }
}

TEST(Renderer, TheReprojectionCheckFailsForPointsOffTheLimb) {
  // The same check with the points moved 10 cm up: most must fail, or it tests nothing (the
  // elbow moved up may still lie on the upper arm).
  int checked = 0;
  const int on_limb = check_truth_on_limb(fist_sequence().dir, Vec3(0, -0.10, 0), &checked);
  CHECK_TRUE(on_limb < checked / 2);
}

TEST(Renderer, GroundTruthFollowsTheLimbModelConvention) {
  for (const Rendered* r : {&fist_sequence(), &pointing_sequence(), &cup_sequence()}) {
    const Loaded l = load(r->dir);
    LONGS_EQUAL(l.info.frames, static_cast<long>(l.truth.size()));
    for (const GroundTruthRow& row : l.truth) {
      DOUBLES_EQUAL(l.info.person.forearm_length, (row.points.p2 - row.points.p1).norm(), 1e-7);
      DOUBLES_EQUAL(l.info.person.hand_length, (row.points.p3 - row.points.p2).norm(), 1e-7);
      // phi of the truth, put through the tracker's limb model, gives the truth back.
      const moccd::Phi phi = moccd::render::phi_of(row.points, 0.04, 0.035);
      const moccd::LimbPoints p = moccd::limb_points(phi, l.info.person);
      CHECK_TRUE((p.p1 - row.points.p1).norm() < 1e-7);
      CHECK_TRUE((p.p2 - row.points.p2).norm() < 1e-6);
      CHECK_TRUE((p.p3 - row.points.p3).norm() < 1e-6);
    }
  }
}

TEST(Renderer, InitIsCoarseButNotTheTruth) {
  for (const Rendered* r : {&fist_sequence(), &pointing_sequence(), &cup_sequence()}) {
    const Loaded l = load(r->dir);
    const moccd::Phi truth = moccd::render::phi_of(l.truth[0].points, l.info.init(moccd::kR1), l.info.init(moccd::kR4));
    const moccd::Phi& init = l.info.init;
    const double offset = (init.head<3>() - truth.head<3>()).norm();
    CHECK_TRUE(offset >= 0.02 - 1e-6 && offset <= 0.04 + 1e-6);
    for (int i = moccd::kAlpha1; i <= moccd::kBeta2; ++i) {
      const double d = std::abs(std::remainder(init(i) - truth(i), 2 * 3.14159265358979323846));
      CHECK_TRUE(d >= 2 * kDeg - 1e-5 && d <= 5 * kDeg + 1e-5);
    }
    // Radii: 5-12 % from the actor's nominal radii, which are 3-6 cm for these persons.
    CHECK_TRUE(init(moccd::kR1) > 0.03 && init(moccd::kR1) < 0.06);
    CHECK_TRUE(init(moccd::kR4) > 0.025 && init(moccd::kR4) < 0.05);
  }
}

TEST(Renderer, CoarseInitPerturbsByTheIntendedAmount) {
  moccd::Phi truth;
  truth << 0.1, -0.05, 1.2, 0.05, 1.7, 0.02, 1.65, 0.045, 0.035;
  for (std::uint64_t seed = 1; seed < 50; ++seed) {
    const moccd::Phi init = moccd::render::coarse_init(truth, seed);
    const double offset = (init.head<3>() - truth.head<3>()).norm();
    CHECK_TRUE(offset >= 0.02 - 1e-12 && offset <= 0.04 + 1e-12);
    for (int i = moccd::kAlpha1; i <= moccd::kBeta2; ++i) {
      const double d = std::abs(init(i) - truth(i));
      CHECK_TRUE(d >= 2 * kDeg - 1e-12 && d <= 5 * kDeg + 1e-12);
    }
    for (int i = moccd::kR1; i <= moccd::kR4; ++i) {
      const double ratio = std::abs(init(i) / truth(i) - 1);
      CHECK_TRUE(ratio >= 0.05 - 1e-12 && ratio <= 0.12 + 1e-12);
    }
  }
}

TEST(Renderer, MeanDistanceIsTheRequestedOne) {
  const Loaded l = load(cup_sequence().dir);
  double mean = 0;
  for (const GroundTruthRow& row : l.truth) mean += ((row.points.p1 + row.points.p2 + row.points.p3) / 3).norm();
  DOUBLES_EQUAL(1.2, mean / l.truth.size(), 0.005);
}

TEST(Renderer, SameSeedSameBytesWhateverTheThreadCount) {
  SequenceSpec spec = small_spec(HandConfiguration::kFist, MotionKind::kScrew, 0, 0.9);
  spec.threads = 1;
  const Rendered again = render_once("fist_again", spec, false);
  CHECK_TRUE(again.ok);
  for (const char* file : {"/rig.yaml", "/sequence.yaml", "/groundtruth.csv", "/timestamps.csv", "/cam0/000000.pgm",
                           "/cam1/000001.pgm", "/cam2/000002.pgm", "/labels/cam2/000001.pgm"}) {
    const std::string a = file_bytes(fist_sequence().dir + file), b = file_bytes(again.dir + file);
    CHECK_TEXT(!a.empty(), file);
    CHECK_TEXT(a == b, file);
  }
  spec.seed = 78;
  spec.frames = 1;
  const Rendered other = render_once("fist_other", spec, false);
  CHECK_TRUE(other.ok);
  CHECK_FALSE(file_bytes(fist_sequence().dir + "/cam0/000000.pgm") == file_bytes(other.dir + "/cam0/000000.pgm"));
  std::filesystem::remove_all(again.dir);
  std::filesystem::remove_all(other.dir);
}

// Twice the speed at twice the frame rate samples the motion at the same moments: the same
// truth and the same images, in half the time.
TEST(Renderer, AFasterMotionShowsTheSamePosesSooner) {
  SequenceSpec spec = small_spec(HandConfiguration::kFist, MotionKind::kScrew, 0, 0.9);
  spec.motion_speed = 2;
  spec.fps *= 2;
  const Rendered fast = render_once("fist_fast", spec, false);
  CHECK_TRUE(fast.ok);
  for (const char* file : {"/groundtruth.csv", "/cam0/000001.pgm", "/cam2/000002.pgm", "/labels/cam1/000002.pgm"}) {
    const std::string a = file_bytes(fist_sequence().dir + file), b = file_bytes(fast.dir + file);
    CHECK_TEXT(!a.empty(), file);
    CHECK_TEXT(a == b, file);
  }
  CHECK_FALSE(file_bytes(fist_sequence().dir + "/timestamps.csv") == file_bytes(fast.dir + "/timestamps.csv"));
  std::filesystem::remove_all(fast.dir);

  std::string error;
  for (double speed : {0.0, -1.0, moccd::render::kMaxMotionSpeed * 1.01}) {
    spec.motion_speed = speed;
    const std::string dir = temp_dir("fist_bad_speed", false);
    CHECK_TRUE(moccd::render::render_sequence(spec, dir, nullptr, error) == moccd::Status::kInvalidArgument);
    STRCMP_CONTAINS("motion_speed", error.c_str());
    std::filesystem::remove_all(dir);
  }
}

TEST(Renderer, ImagesLookLikeCameraImages) {
  // Not blank, not saturated, with noise: neighbouring pixels of a flat area differ.
  const cv::Mat image = cv::imread(fist_sequence().dir + "/cam1/000002.pgm", cv::IMREAD_UNCHANGED);
  CHECK_EQUAL(320, image.cols);
  CHECK_EQUAL(240, image.rows);
  double lo, hi;
  cv::minMaxLoc(image, &lo, &hi);
  CHECK_TRUE(lo < 40 && hi > 180);
  const double m = cv::mean(image)[0];
  CHECK_TRUE(m > 60 && m < 190);
  const cv::Mat labels = cv::imread(fist_sequence().dir + "/labels/cam1/000002.pgm", cv::IMREAD_UNCHANGED);
  int limb = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) limb += labels.at<unsigned char>(y, x) >= 2 ? 1 : 0;
  CHECK_TRUE(limb > 1000);  // the arm covers a fair part of the view at 0.9 m
}

TEST(Renderer, FileHalReplaysTheRenderedSequenceWithoutHeap) {
  moccd::hal::FileCaptureConfig config;
  config.sequence_dir = cup_sequence().dir;
  moccd::hal::FileCapture capture(config);
  CHECK_TEXT(moccd::ok(capture.start()), capture.last_error().c_str());
  const cv::Mat reference = cv::imread(cup_sequence().dir + "/cam2/000001.pgm", cv::IMREAD_UNCHANGED);
  int frames = 0;
  bool matches = false;
  {
    moccd::test::HeapCounter heap;
    const moccd::hal::FrameSet* set = nullptr;
    while (capture.acquire(&set, 100) == Status::kOk) {
      CHECK_EQUAL(3, set->present_count());
      if (set->frame_index == 1) {
        matches = set->cameras[2].image.at(17, 33) == reference.at<unsigned char>(33, 17) &&
                  set->cameras[2].image.at(300, 200) == reference.at<unsigned char>(200, 300);
      }
      ++frames;
      capture.release(set);
    }
    LONGS_EQUAL(0, heap.allocations());
  }
  LONGS_EQUAL(3, frames);
  CHECK_TRUE(matches);
  CHECK_TRUE(capture.stats().errors == 0);
}

TEST(Renderer, MotionBlurSoftensTheMovingLimbOnly) {
  // The same frame of a fast lateral motion, without and with motion blur over a long exposure:
  // the blurred limb's outline has less gradient energy; the static background keeps its own.
  SequenceSpec spec = small_spec(HandConfiguration::kOutstretched, MotionKind::kLateral, 1, 1.0);
  spec.frames = 5;  // frame 4 (1 s) is mid-stroke: the limb moves fastest
  spec.rig = "mono";
  spec.exposure_time = 0.05;
  const Rendered sharp = render_once("blur_off", spec, false);
  spec.motion_blur = 8;
  const Rendered blurred = render_once("blur_on", spec, false);
  CHECK_TRUE(sharp.ok && blurred.ok);
  const cv::Mat a = cv::imread(sharp.dir + "/cam0/000004.pgm", cv::IMREAD_UNCHANGED);
  const cv::Mat b = cv::imread(blurred.dir + "/cam0/000004.pgm", cv::IMREAD_UNCHANGED);
  const cv::Mat labels = cv::imread(sharp.dir + "/labels/cam0/000004.pgm", cv::IMREAD_UNCHANGED);
  double limb[2] = {0, 0}, scene[2] = {0, 0};
  const cv::Mat* images[2] = {&a, &b};
  for (int y = 3; y + 3 < labels.rows; ++y) {
    for (int x = 3; x + 3 < labels.cols; ++x) {
      // Near the outline of forearm or hand (labels 3, 4), or far from any limb part.
      bool near_limb = false, near_any = false;
      for (int dy = -3; dy <= 3; ++dy) {
        for (int dx = -3; dx <= 3; ++dx) {
          const int l = labels.at<unsigned char>(y + dy, x + dx);
          near_limb = near_limb || l == 3 || l == 4;
          near_any = near_any || l != 0;
        }
      }
      for (int i = 0; i < 2; ++i) {
        const cv::Mat& m = *images[i];
        const double g = std::abs(m.at<unsigned char>(y, x + 1) - m.at<unsigned char>(y, x - 1)) +
                         std::abs(m.at<unsigned char>(y + 1, x) - m.at<unsigned char>(y - 1, x));
        if (near_limb) limb[i] += g;
        if (!near_any) scene[i] += g;
      }
    }
  }
  CHECK_TRUE(limb[0] > 0 && scene[0] > 0);
  CHECK_TEXT(limb[1] < 0.9 * limb[0], StringFromFormat("limb gradient %g -> %g", limb[0], limb[1]).asCharString());
  DOUBLES_EQUAL(1.0, scene[1] / scene[0], 0.01);
  std::filesystem::remove_all(sharp.dir);
  std::filesystem::remove_all(blurred.dir);
}

// The held-out suite covers the standard suite's entries on other scenes: same motion,
// configuration, person and distance, another seed, its own names.
TEST(Renderer, ValidationSuiteIsTheStandardOneOnOtherScenes) {
  std::vector<SequenceSpec> standard, validation;
  CHECK_TRUE(suite_by_name("standard", &standard));
  CHECK_TRUE(suite_by_name("validation", &validation));
  LONGS_EQUAL(standard.size(), validation.size());
  for (std::size_t i = 0; i < standard.size(); ++i) {
    const SequenceSpec& s = standard[i];
    const SequenceSpec& v = validation[i];
    STRCMP_EQUAL(("v" + s.name.substr(1)).c_str(), v.name.c_str());
    CHECK_TRUE(v.motion == s.motion && v.configuration == s.configuration);
    LONGS_EQUAL(s.person, v.person);
    DOUBLES_EQUAL(s.distance, v.distance, 0);
    CHECK_TRUE(v.seed != s.seed);
    LONGS_EQUAL(80, v.frames);
  }
}

namespace {

// Pixels of the limb (forearm, hand) in a label image.
int limb_pixels(const cv::Mat& labels) {
  int n = 0;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) n += (labels.at<unsigned char>(y, x) == 3 || labels.at<unsigned char>(y, x) == 4);
  return n;
}

int person_pixels(const cv::Mat& labels) { return cv::countNonZero(labels); }

}  // namespace

// The pole crosses in front of the limb: at mid-crossing (frame 2 of 4 at 4 fps: half the
// sequence, the pole on the rig's axis) it hides part of the limb and only hides (no limb pixel
// where there was none), and before the crossing (frame 0) the images are byte-identical to the
// sequence without it.
TEST(Renderer, APoleCrossesInFrontOfTheLimb) {
  SequenceSpec spec = small_spec(HandConfiguration::kOutstretched, MotionKind::kLateral, 1, 1.0);
  spec.frames = 4;
  spec.rig = "mono";
  const Rendered open = render_once("pole_off", spec, false);
  spec.occluder = true;
  const Rendered hidden = render_once("pole_on", spec, false);
  CHECK_TRUE(open.ok && hidden.ok);
  STRCMP_EQUAL(file_bytes(open.dir + "/cam0/000000.pgm").c_str(), file_bytes(hidden.dir + "/cam0/000000.pgm").c_str());
  const cv::Mat a = cv::imread(open.dir + "/labels/cam0/000002.pgm", cv::IMREAD_UNCHANGED);
  const cv::Mat b = cv::imread(hidden.dir + "/labels/cam0/000002.pgm", cv::IMREAD_UNCHANGED);
  const int seen = limb_pixels(a), left = limb_pixels(b);
  CHECK_TEXT(seen > 500, StringFromFormat("limb pixels without the pole: %d", seen).asCharString());
  CHECK_TEXT(left < 0.9 * seen && left > 0, StringFromFormat("limb pixels %d -> %d", seen, left).asCharString());
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x)
      if (b.at<unsigned char>(y, x) != 0) LONGS_EQUAL(a.at<unsigned char>(y, x), b.at<unsigned char>(y, x));
  // The pole is a vertical band: the columns it covers at mid-height are covered on every row.
  const cv::Mat image_a = cv::imread(open.dir + "/cam0/000002.pgm", cv::IMREAD_UNCHANGED);
  const cv::Mat image_b = cv::imread(hidden.dir + "/cam0/000002.pgm", cv::IMREAD_UNCHANGED);
  int x0 = image_a.cols, x1 = -1;
  for (int x = 0; x < image_a.cols; ++x) {
    bool column_differs = false;
    for (int y = 0; y < image_a.rows; ++y) column_differs = column_differs || image_a.at<unsigned char>(y, x) != image_b.at<unsigned char>(y, x);
    if (column_differs) {
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
    }
  }
  CHECK_TEXT(x1 - x0 > 10 && x1 - x0 < image_a.cols / 2, StringFromFormat("pole columns %d..%d", x0, x1).asCharString());
  std::filesystem::remove_all(open.dir);
  std::filesystem::remove_all(hidden.dir);
}

// The person leaves the view and comes back: 20 frames at 4 fps (5 s), away from 2.25 s to 3 s
// (frames 9 to 12): no pixel of the person in those frames, the limb seen at the start and again
// at the end, and the ground truth moved by the offset.
TEST(Renderer, ThePersonLeavesTheViewAndComesBack) {
  SequenceSpec spec = small_spec(HandConfiguration::kFist, MotionKind::kScrew, 0, 1.1);
  spec.frames = 20;
  spec.rig = "mono";
  spec.leave_view = true;
  const Rendered r = render_once("leave", spec, false);
  CHECK_TRUE(r.ok);
  std::vector<GroundTruthRow> truth;
  std::string error;
  CHECK_TRUE(moccd::ok(moccd::load_ground_truth(r.dir, truth, error)));
  for (int f = 0; f < spec.frames; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "/labels/cam0/%06d.pgm", f);
    const cv::Mat labels = cv::imread(r.dir + name, cv::IMREAD_UNCHANGED);
    const std::string where = "frame " + std::to_string(f);
    if (f >= 9 && f <= 12) {
      LONGS_EQUAL_TEXT(0, person_pixels(labels), where.c_str());
      CHECK_TEXT(truth[static_cast<std::size_t>(f)].points.p3.x() < -1.0, where.c_str());
    }
    if (f == 0 || f == spec.frames - 1) CHECK_TEXT(limb_pixels(labels) > 200, where.c_str());
  }
  DOUBLES_EQUAL(0.0, moccd::render::leave_view_offset(0.0, 5.0, 1.1), 0);
  DOUBLES_EQUAL(-1.6, moccd::render::leave_view_offset(2.5, 5.0, 1.1), 1e-12);
  DOUBLES_EQUAL(0.0, moccd::render::leave_view_offset(4.0, 5.0, 1.1), 0);
  std::filesystem::remove_all(r.dir);
}

TEST(Renderer, OcclusionSuiteHasBothKinds) {
  std::vector<SequenceSpec> suite;
  CHECK_TRUE(suite_by_name("occlusion", &suite));
  LONGS_EQUAL(4, suite.size());
  int occluded = 0, leaving = 0;
  for (const SequenceSpec& s : suite) {
    CHECK_TRUE(s.occluder != s.leave_view);
    occluded += s.occluder;
    leaving += s.leave_view;
    LONGS_EQUAL(120, s.frames);
  }
  LONGS_EQUAL(2, occluded);
  LONGS_EQUAL(2, leaving);
}

// The ranking suite has every configuration x motion x person once, under its own seeds (none
// shared with another suite, so its scenes are held out), at distances over the standard suite's
// range that every person and every motion meets at every one of the 20 levels.
TEST(Renderer, RankingSuiteHasEveryCombinationOnceOnItsOwnSeeds) {
  std::vector<SequenceSpec> ranking;
  CHECK_TRUE(suite_by_name("ranking", &ranking));
  LONGS_EQUAL(80, ranking.size());
  std::set<std::uint64_t> other_seeds;
  for (const char* name : {"standard", "short", "validation", "occlusion"}) {
    std::vector<SequenceSpec> suite;
    CHECK_TRUE(suite_by_name(name, &suite));
    for (const SequenceSpec& s : suite) other_seeds.insert(s.seed);
  }
  std::set<std::tuple<int, int, int>> combinations;
  std::set<std::uint64_t> seeds;
  std::set<std::string> names;
  std::vector<std::set<long>> levels_of_person(4), levels_of_motion(4);
  for (std::size_t i = 0; i < ranking.size(); ++i) {
    const SequenceSpec& s = ranking[i];
    char expected[64];
    std::snprintf(expected, sizeof expected, "r%02d_%s_%s_p%d", static_cast<int>(i + 1),
                  moccd::render::motion_name(s.motion), moccd::render::configuration_name(s.configuration),
                  s.person + 1);
    STRCMP_EQUAL(expected, s.name.c_str());
    combinations.insert({static_cast<int>(s.motion), static_cast<int>(s.configuration), s.person});
    CHECK_TEXT(other_seeds.count(s.seed) == 0, s.name.c_str());
    seeds.insert(s.seed);
    names.insert(s.name);
    LONGS_EQUAL(60, s.frames);
    DOUBLES_EQUAL(15, s.fps, 0);
    CHECK_TRUE(!s.occluder && !s.leave_view);
    CHECK_TEXT(s.distance >= 0.85 - 1e-12 && s.distance <= 1.75 + 1e-12, s.name.c_str());
    const long level = std::lround((s.distance - 0.85) / 0.90 * 19);
    DOUBLES_EQUAL(0.85 + 0.90 * static_cast<double>(level) / 19, s.distance, 1e-12);
    levels_of_person[static_cast<std::size_t>(s.person)].insert(level);
    levels_of_motion[static_cast<std::size_t>(s.motion)].insert(level);
  }
  LONGS_EQUAL(80, combinations.size());
  LONGS_EQUAL(80, seeds.size());
  LONGS_EQUAL(80, names.size());
  for (int k = 0; k < 4; ++k) {
    LONGS_EQUAL(20, levels_of_person[static_cast<std::size_t>(k)].size());
    LONGS_EQUAL(20, levels_of_motion[static_cast<std::size_t>(k)].size());
  }
}

// The suites others have measured on keep their scenes: their seeds and lengths are fixed.
TEST(Renderer, TheMeasuredSuitesKeepTheirSeedsAndLengths) {
  struct Pinned {
    const char* suite;
    std::size_t size;
    std::uint64_t first_seed;
    int frames;
  };
  for (const Pinned& p : {Pinned{"standard", 14, 1001, 120}, Pinned{"validation", 14, 2001, 80},
                          Pinned{"occlusion", 4, 3001, 120}}) {
    std::vector<SequenceSpec> suite;
    CHECK_TRUE(suite_by_name(p.suite, &suite));
    LONGS_EQUAL_TEXT(p.size, suite.size(), p.suite);
    for (std::size_t i = 0; i < suite.size(); ++i) {
      LONGS_EQUAL_TEXT(p.first_seed + i, suite[i].seed, suite[i].name.c_str());
      LONGS_EQUAL_TEXT(p.frames, suite[i].frames, suite[i].name.c_str());
    }
  }
  std::vector<SequenceSpec> suite;
  CHECK_FALSE(suite_by_name("rank", &suite));
}

namespace {

// Mean grey level of each of 4 x 3 blocks of an image: coarse enough to ignore a rounding
// difference in a few pixels, fine enough that a poster, a box or the light moved shows.
std::vector<double> block_means(const cv::Mat& image) {
  std::vector<double> means;
  for (int by = 0; by < 3; ++by) {
    for (int bx = 0; bx < 4; ++bx) {
      const cv::Rect block(bx * image.cols / 4, by * image.rows / 3, image.cols / 4, image.rows / 3);
      means.push_back(cv::mean(image(block))[0]);
    }
  }
  return means;
}

// Whether measured figures match pinned ones; on a difference prints the measured ones in the form
// of the pin, so that a deliberate change of the renderer is one paste.
bool matches_pin(const char* what, const std::vector<double>& pinned, const std::vector<double>& measured,
                 double tolerance) {
  bool same = pinned.size() == measured.size();
  for (std::size_t i = 0; same && i < pinned.size(); ++i) same = std::fabs(pinned[i] - measured[i]) <= tolerance;
  if (!same) {
    std::fprintf(stderr, "\n%s differs from its pin; measured:\n", what);
    for (double v : measured) std::fprintf(stderr, " %.10g,", v);
    std::fprintf(stderr, "\n");
  }
  return same;
}

}  // namespace

// The scene, the motion, the rig and the coarse initialisation of one short sequence, pinned:
// they are drawn from one random stream each, in an order that C++ leaves to the compiler when
// two draws share an expression (render/random.hpp). Fails when a compiler, or a change to the
// renderer, renders other sequences for the seeds every measured figure of docs/ was taken on.
// The pins are GCC 12's render, which clang 14 reproduces.
TEST(Renderer, TheSameSeedRendersTheSameSceneWithEveryCompiler) {
  // p1, p2, p3 of frames 0 to 2 (m); fx, cy, k1 and t of each camera; the coarse phi; the block
  // means of two images.
  const std::vector<double> pinned_truth = {
      -0.20647987,  0.067064227, 0.908490132, 0.03761007,   0.066881606, 0.887393505, 0.130928592,
      0.02424899,   0.890504109, -0.207760474, 0.066587399, 0.909300662, 0.036324827, 0.068103367,
      0.888204035,  0.130050322, 0.026493469, 0.892643677,  -0.209567014, 0.065799624, 0.910361119,
      0.033400496,  0.042417543, 0.889264492, 0.124840532,  0.001207158, 0.911081605};
  const std::vector<double> pinned_rig = {
      253.6160674, 118.1088866, -0.2368055584, 0.03425898312, -0.03238985645, -0.0007454495282,
      257.1134096, 120.8410521, -0.2464234272, -0.06784875242, -0.03436820278, 0.0002543503004,
      257.7954321, 121.5615378, -0.2614362512, 0.0343724201,  0.06750084827,  0.0005525722973};
  const std::vector<double> pinned_init = {-0.213997, 0.050801,  0.893406, 0.127164, 0.04967,
                                           -0.089154, -0.353076, 0.033797, 0.035148};
  const std::vector<double> pinned_first_image = {94.713125,   93.57578125, 96.9159375,  96.47625,
                                                  92.3353125,  88.194375,   100.2423438, 80.643125,
                                                  105.0029688, 94.79453125, 86.42390625, 77.3125};
  const std::vector<double> pinned_last_image = {99.32671875, 90.965625,   99.448125,   103.6284375,
                                                 90.02578125, 105.3804688, 105.7546875, 77.35796875,
                                                 107.186875,  80.778125,   78.23671875, 78.24640625};

  const Loaded l = load(fist_sequence().dir);
  std::vector<double> truth;
  for (const GroundTruthRow& row : l.truth) {
    for (const Vec3& p : {row.points.p1, row.points.p2, row.points.p3}) truth.insert(truth.end(), {p.x(), p.y(), p.z()});
  }
  std::vector<double> rig;
  for (int c = 0; c < l.rig.camera_count; ++c) {
    const moccd::CameraIntrinsics& in = l.rig.cameras[c].intrinsics();
    const Vec3& t = l.rig.cameras[c].t();
    rig.insert(rig.end(), {in.fx, in.cy, in.k1, t.x(), t.y(), t.z()});
  }
  const std::vector<double> init(l.info.init.data(), l.info.init.data() + l.info.init.size());
  const cv::Mat first = cv::imread(fist_sequence().dir + "/cam0/000000.pgm", cv::IMREAD_UNCHANGED);
  const cv::Mat last = cv::imread(fist_sequence().dir + "/cam2/000002.pgm", cv::IMREAD_UNCHANGED);

  // Every group is compared, so that a failure prints all that moved. The tolerances are the
  // files' decimals (truth 9, init 6) and a hundredth of a grey level.
  bool same = matches_pin("ground truth", pinned_truth, truth, 2e-9);
  same &= matches_pin("rig", pinned_rig, rig, 1e-6);
  same &= matches_pin("coarse init", pinned_init, init, 1e-6);
  same &= matches_pin("cam0/000000.pgm", pinned_first_image, block_means(first), 0.01);
  same &= matches_pin("cam2/000002.pgm", pinned_last_image, block_means(last), 0.01);
  CHECK_TRUE(same);
}
