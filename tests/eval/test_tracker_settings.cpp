// The tracker settings of the evaluation tools' --config FILE and --set KEY=VALUE: the daemon's
// keys, ranges and messages (read_tracker_section), the file's other sections not read, --set
// over --config, the checks across keys, and the record of what was given.
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "moccd/eval/tracker_settings.hpp"

#include <CppUTest/TestHarness.h>

using moccd::HandOutline;
using moccd::MotionModel;
using moccd::Reinitialisation;
using moccd::TrackerConfig;
using moccd::TrackerSetting;
using moccd::eval::settings_text;
using moccd::eval::TrackerSettings;

namespace {

// Off the defaults in every kind of key, so that a key the record prints under a wrong name or
// value shows.
TrackerConfig off_default() {
  TrackerConfig t;
  t.model_count = 2;
  t.models[0] = MotionModel::kConstantPosition;
  t.models[1] = MotionModel::kConstantAcceleration;
  t.camera_mask = 5;
  t.tracking_confirmation = 0.7;
  t.degraded_confirmation = 0.3;
  t.max_weak_seconds = 1.25;
  t.weak_valid_at_start = true;
  t.min_hand_view_angle = 0.25;
  t.coast_frames = 4;
  t.reinitialisation = Reinitialisation::kCoarsePose;
  t.nominal_frame_interval = 1.0 / 30.0;
  t.prior_frame_interval = 0;  // a constant prior
  t.prior_sigma[3] = 0.1;
  t.initial_sigma[8] = 0.01;
  t.moccd.samples_per_camera = 24;
  t.moccd.max_half_window = 30;
  t.moccd.max_iterations = 10;
  t.moccd.gamma1 = 0.1;
  t.moccd.min_radius = 0.02;
  t.moccd.sigma_quantum = 0.015;
  t.moccd.hand_outline = HandOutline::kPointing;
  return t;
}

// yaml-cpp builds function-local statics the first time it meets a construct; every kind of
// value is read once before the tests, so that CppUTest does not count them as a test's leak.
const bool g_yaml_statics_built = [] {
  TrackerSettings settings;
  std::string error;
  for (const TrackerSetting& s : moccd::tracker_settings(off_default())) settings.assign(s.key + "=" + s.yaml, error);
  settings.assign("tracker.filters=[cv, ca", error);
  return true;
}();

}  // namespace

TEST_GROUP(EvalTrackerSettings) {
  std::string dir;
  std::string error;
  TrackerSettings settings;
  void setup() override {
    char pattern[] = "/tmp/moccd_tracker_settings_XXXXXX";
    CHECK(mkdtemp(pattern) != nullptr);
    dir = pattern;
  }
  void teardown() override { std::filesystem::remove_all(dir); }

  std::string write(const std::string& text) {
    const std::string path = dir + "/config.yaml";
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  void expect_refused(const std::string& assignment, const char* message) {
    TrackerSettings fresh;
    CHECK_TEXT(!fresh.assign(assignment, error), assignment.c_str());
    STRCMP_CONTAINS(message, error.c_str());
  }
};

TEST(EvalTrackerSettings, TheDaemonsExampleConfigIsReadAsItIs) {
  // Its hal, rig, output and health sections are not the tracker's: not read, not refused.
  CHECK_TEXT(settings.load_file(std::string(MOCCD_SOURCE_DIR) + "/config/moccd-trackd.example.yaml", error),
             error.c_str());
  CHECK_TEXT(settings.check(error), error.c_str());
  LONGS_EQUAL(3, settings.config().model_count);
  LONGS_EQUAL(7, settings.config().camera_mask);
  LONGS_EQUAL(48, settings.config().moccd.samples_per_camera);
  CHECK(settings.given("tracker.moccd.max_iterations"));
  CHECK(settings.given("tracker.parallel_instances"));
  CHECK(!settings.given("tracker.moccd.gamma1"));
}

TEST(EvalTrackerSettings, AssignmentsSetNestedAndTopLevelKeys) {
  CHECK_TEXT(settings.assign("tracker.moccd.max_iterations=10", error), error.c_str());
  CHECK_TEXT(settings.assign("tracker.moccd.gamma1=0.25", error), error.c_str());
  CHECK_TEXT(settings.assign("tracker.filters=[cv, ca]", error), error.c_str());
  CHECK_TEXT(settings.assign("tracker.reinitialisation=coarse_pose", error), error.c_str());
  const TrackerConfig& t = settings.config();
  LONGS_EQUAL(10, t.moccd.max_iterations);
  DOUBLES_EQUAL(0.25, t.moccd.gamma1, 0);
  DOUBLES_EQUAL(0, TrackerConfig{}.moccd.sigma_quantum, 0);
  CHECK_TEXT(settings.assign("tracker.moccd.sigma_quantum=0.02", error), error.c_str());
  DOUBLES_EQUAL(0.02, settings.config().moccd.sigma_quantum, 0);
  LONGS_EQUAL(2, t.model_count);
  CHECK(t.models[0] == MotionModel::kConstantVelocity);
  CHECK(t.models[1] == MotionModel::kConstantAcceleration);
  CHECK(t.reinitialisation == Reinitialisation::kCoarsePose);
  LONGS_EQUAL(TrackerConfig{}.moccd.samples_per_camera, t.moccd.samples_per_camera);
  CHECK(t.moccd.hand_outline == HandOutline::kPaper);
  CHECK_TEXT(settings.assign("tracker.moccd.hand_outline=pointing", error), error.c_str());
  CHECK(settings.config().moccd.hand_outline == HandOutline::kPointing);
  CHECK_FALSE(settings.assign("tracker.moccd.hand_outline=fist", error));
  STRCMP_CONTAINS("tracker.moccd.hand_outline: must be paper or pointing", error.c_str());
  // The prior's rate: a frame interval in the tracker, 0 a constant prior.
  DOUBLES_EQUAL(1.0 / 15.0, TrackerConfig{}.prior_frame_interval, 1e-15);
  CHECK_TEXT(settings.assign("tracker.prior_fps=30", error), error.c_str());
  DOUBLES_EQUAL(1.0 / 30.0, settings.config().prior_frame_interval, 1e-15);
  CHECK_TEXT(settings.assign("tracker.prior_fps=0", error), error.c_str());
  DOUBLES_EQUAL(0, settings.config().prior_frame_interval, 0);
}

TEST(EvalTrackerSettings, AssignmentsApplyOverTheFile) {
  const std::string path = write(
      "version: 1\nhal: v4l2\nbogus_section: {a: 1}\n"
      "tracker:\n  coast_frames: 5\n  moccd:\n    max_iterations: 12\n    samples_per_camera: 24\n");
  CHECK_TEXT(settings.load_file(path, error), error.c_str());
  CHECK_TEXT(settings.assign("tracker.moccd.max_iterations=7", error), error.c_str());
  LONGS_EQUAL(7, settings.config().moccd.max_iterations);
  LONGS_EQUAL(24, settings.config().moccd.samples_per_camera);
  LONGS_EQUAL(5, settings.config().coast_frames);
  // Each key once, in the order first given.
  LONGS_EQUAL(3, settings.given_keys().size());
  STRCMP_EQUAL("tracker.coast_frames", settings.given_keys()[0].c_str());
  STRCMP_EQUAL("tracker.moccd.max_iterations", settings.given_keys()[1].c_str());
}

TEST(EvalTrackerSettings, AnUnknownKeyIsNamed) {
  expect_refused("tracker.moccd.gamma9=1", "--set: tracker.moccd.gamma9: unknown key");
  expect_refused("tracker.speed=1", "--set: tracker.speed: unknown key");
  expect_refused("tracker.moccd.max_iterations.x=1", "--set: tracker.moccd.max_iterations.x: unknown key");
  expect_refused("health.max_skew_ms=5", "health.max_skew_ms: only keys of the tracker: section");
  const std::string path = write("tracker:\n  moccd:\n    sample_per_camera: 24\n");
  CHECK(!settings.load_file(path, error));
  STRCMP_CONTAINS(("config " + path + ": tracker.moccd.sample_per_camera: unknown key").c_str(), error.c_str());
}

TEST(EvalTrackerSettings, AValueOutOfRangeIsNamedWithTheRange) {
  expect_refused("tracker.moccd.max_iterations=0", "--set: tracker.moccd.max_iterations: must be in [1, 1000]");
  expect_refused("tracker.moccd.samples_per_camera=97", "tracker.moccd.samples_per_camera: must be in [4, 96]");
  expect_refused("tracker.moccd.max_half_window=41", "tracker.moccd.max_half_window: must be in [1, 40]");
  expect_refused("tracker.moccd.gamma1=fast", "tracker.moccd.gamma1: must be a number");
  expect_refused("tracker.moccd.sigma_quantum=0.6", "tracker.moccd.sigma_quantum: must be in [0, 0.5]");
  expect_refused("tracker.moccd.sigma_quantum=-0.01", "tracker.moccd.sigma_quantum: must be in [0, 0.5]");
  expect_refused("tracker.moccd.max_iterations=2.5", "tracker.moccd.max_iterations: must be an integer");
  expect_refused("tracker.filters=[cv, cv]", "tracker.filters: a model appears twice");
  expect_refused("tracker.prior_fps=-15", "tracker.prior_fps: must be in [0, 1000]");
  const std::string path = write("tracker:\n  tracking_confirmation: 1.5\n");
  CHECK(!settings.load_file(path, error));
  STRCMP_CONTAINS("tracker.tracking_confirmation: must be in [0, 1]", error.c_str());
}

TEST(EvalTrackerSettings, BadSyntaxIsRefused) {
  expect_refused("tracker.moccd.max_iterations", "not KEY=VALUE");
  expect_refused("=10", "not KEY=VALUE");
  expect_refused("tracker.moccd.max_iterations=", "not KEY=VALUE");
  expect_refused("tracker.=3", "only keys of the tracker: section");
  expect_refused("tracker.moccd.=3", "unknown key");
  expect_refused("tracker.filters=[cv, ca", "tracker.filters: the value is not YAML");
  CHECK(!settings.load_file(write("tracker:\n  coast_frames: [1\n"), error));
  STRCMP_CONTAINS("line ", error.c_str());
  CHECK(!settings.load_file(write("hal: file\n"), error));
  STRCMP_CONTAINS("tracker: no such section", error.c_str());
  CHECK(!settings.load_file(dir + "/nothing.yaml", error));
  STRCMP_CONTAINS((dir + "/nothing.yaml").c_str(), error.c_str());
}

TEST(EvalTrackerSettings, TheChecksAcrossKeysComeAfterEverything) {
  // min_iterations 3 by default: a maximum of 2 alone is refused, with a minimum of 1 it is not.
  CHECK_TEXT(settings.assign("tracker.moccd.max_iterations=2", error), error.c_str());
  CHECK(!settings.check(error));
  STRCMP_CONTAINS("tracker.moccd.min_iterations: must not exceed max_iterations", error.c_str());
  CHECK_TEXT(settings.assign("tracker.moccd.min_iterations=1", error), error.c_str());
  CHECK_TEXT(settings.check(error), error.c_str());
  CHECK_TEXT(settings.assign("tracker.moccd.min_half_window=30", error), error.c_str());
  CHECK_TEXT(settings.assign("tracker.moccd.max_half_window=20", error), error.c_str());
  CHECK(!settings.check(error));
  STRCMP_CONTAINS("tracker.moccd.min_half_window: must not exceed max_half_window", error.c_str());
}

TEST(EvalTrackerSettings, TheRecordHoldsWhatWasGivenOrChangedWithTheValueUsed) {
  STRCMP_EQUAL("defaults", settings_text(settings.changed()).c_str());
  // Given at its default value: still recorded, it was asked for.
  CHECK_TEXT(settings.assign("tracker.moccd.max_iterations=20", error), error.c_str());
  CHECK_TEXT(settings.assign("tracker.moccd.samples_per_camera=24", error), error.c_str());
  // Changed by other means (moccd-eval's --filters): recorded with its value.
  settings.config().model_count = 1;
  settings.config().models[0] = MotionModel::kConstantVelocity;
  const auto changed = settings.changed();
  LONGS_EQUAL(3, changed.size());
  STRCMP_EQUAL("tracker.filters", changed[0].key.c_str());
  STRCMP_EQUAL("[cv]", changed[0].yaml.c_str());
  CHECK(!changed[0].numeric);
  STRCMP_EQUAL("tracker.moccd.samples_per_camera", changed[1].key.c_str());
  CHECK(changed[1].numeric);
  DOUBLES_EQUAL(24, changed[1].number, 0);
  STRCMP_EQUAL("tracker.filters=[cv] tracker.moccd.samples_per_camera=24 tracker.moccd.max_iterations=20",
               settings_text(changed).c_str());
}

TEST(EvalTrackerSettings, EverySettingReadsBackAsTheSameValue) {
  settings.config() = off_default();
  const TrackerConfig& t = settings.config();
  const auto wanted = moccd::tracker_settings(t);
  LONGS_EQUAL(13 + 1 + 8 + 26, wanted.size());  // top-level keys but parallel_instances; outline; ints; reals
  TrackerSettings again;
  for (const TrackerSetting& s : wanted) CHECK_TEXT(again.assign(s.key + "=" + s.yaml, error), error.c_str());
  const auto got = moccd::tracker_settings(again.config());
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    STRCMP_EQUAL(wanted[i].key.c_str(), got[i].key.c_str());
    STRCMP_EQUAL(wanted[i].yaml.c_str(), got[i].yaml.c_str());
  }
  LONGS_EQUAL(20, settings.changed().size());  // every key changed above, and none else
}
