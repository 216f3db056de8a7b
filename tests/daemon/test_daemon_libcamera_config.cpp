// The daemon configuration's libcamera section: camera ids (any: the next camera libcamera lists),
// size and rate, read in every build; whether the backend exists is the validation's question.
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "daemon/daemon_config.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::daemon;

namespace {

Status load_yaml(const char* yaml, DaemonConfig& config, Message& error) {
  const std::string path =
      std::string("/tmp/moccd_libcamera_config_test_") + std::to_string(getpid()) + ".yaml";
  FILE* f = std::fopen(path.c_str(), "w");
  CHECK(f != nullptr);
  std::fputs(yaml, f);
  std::fclose(f);
  const Status status = load_daemon_config(path.c_str(), config, error);
  std::remove(path.c_str());
  return status;
}

const char* const kTwoCameras =
    "version: 1\nhal: libcamera\nlibcamera:\n"
    "  cameras: [any, 'platform/vimc.0 Sensor B']\n"
    "  width: 600\n  height: 480\n  fps: 15\n";

// yaml-cpp builds function-local statics the first time it meets a construct (here a quoted
// scalar); parsed once before the tests so that CppUTest does not count them as a test's leak.
const bool g_yaml_statics_built = [] {
  DaemonConfig config;
  Message error;
  load_yaml(kTwoCameras, config, error);
  return true;
}();

}  // namespace

TEST_GROUP(LibcameraConfig) {
  DaemonConfig config;
  Message error;
};

TEST(LibcameraConfig, CamerasSizeAndRate) {
  CHECK_TEXT(ok(load_yaml(kTwoCameras, config, error)), error.c_str());
  CHECK(config.hal == HalKind::kLibcamera);
  CHECK(config.have_libcamera);
  LONGS_EQUAL(2, config.libcamera.camera_count);
  STRCMP_EQUAL("", config.libcamera.camera_ids[0]);
  STRCMP_EQUAL("platform/vimc.0 Sensor B", config.libcamera.camera_ids[1]);
  LONGS_EQUAL(600, config.libcamera.width);
  LONGS_EQUAL(480, config.libcamera.height);
  LONGS_EQUAL(1, config.libcamera.interval_numerator);
  LONGS_EQUAL(15, config.libcamera.interval_denominator);
}

TEST(LibcameraConfig, ErrorsNameTheKey) {
  CHECK(!ok(load_yaml("version: 1\nlibcamera: {}\n", config, error)));
  STRCMP_CONTAINS("libcamera.cameras", error.c_str());
  CHECK(!ok(load_yaml("version: 1\nlibcamera: {cameras: [a, b, c, d]}\n", config, error)));
  STRCMP_CONTAINS("libcamera.cameras", error.c_str());
  CHECK(!ok(load_yaml("version: 1\nlibcamera: {cameras: [any], width: 600}\n", config, error)));
  STRCMP_CONTAINS("libcamera.width", error.c_str());
  CHECK(!ok(load_yaml("version: 1\nlibcamera: {cameras: [any], devices: [x]}\n", config, error)));
  STRCMP_CONTAINS("libcamera.devices: unknown key", error.c_str());
}

TEST(LibcameraConfig, TheSensorHeadStillNeedsItsRigOrTheBackend) {
  CHECK(ok(load_yaml("version: 1\nhal: libcamera\nlibcamera: {cameras: [any]}\n"
                     "output: {key_file: /etc/moccd/moccd.key}\n",
                     config, error)));
  CHECK(!ok(validate_daemon_config(config, false, error)));
  // With the backend built the rig is missing next; without it the build says so.
  CHECK_TEXT(std::strstr(error.c_str(), "config: rig:") != nullptr ||
                 std::strstr(error.c_str(), "no libcamera backend") != nullptr,
             error.c_str());
  DaemonConfig bare;
  CHECK(ok(load_yaml("version: 1\nhal: libcamera\noutput: {key_file: /etc/moccd/moccd.key}\n", bare,
                     error)));
  CHECK(!ok(validate_daemon_config(bare, false, error)));
  STRCMP_CONTAINS("libcamera", error.c_str());
}
