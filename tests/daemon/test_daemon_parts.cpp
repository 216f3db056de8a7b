// The daemon's parts on their own: rings, latency figures, configuration errors, destinations,
// session numbers, and the systemd notification protocol against a socket the test owns.
#include <arpa/inet.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "daemon/daemon_config.hpp"
#include "daemon/latency_histogram.hpp"
#include "daemon/pose_sender.hpp"
#include "daemon/session.hpp"
#include "daemon/spsc_ring.hpp"
#include "daemon/systemd_notifier.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>

using namespace moccd;
using namespace moccd::daemon;

namespace {

std::string temp_path(const char* name) {
  return std::string("/tmp/moccd_daemon_test_") + std::to_string(getpid()) + "_" + name;
}

void write_file(const std::string& path, const std::string& text) {
  FILE* f = std::fopen(path.c_str(), "w");
  CHECK(f != nullptr);
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

// Loads `yaml` as a config file; returns the status and leaves the message in `error`.
Status load_text(const std::string& yaml, DaemonConfig& config, Message& error) {
  const std::string path = temp_path("config.yaml");
  write_file(path, yaml);
  const Status status = load_daemon_config(path.c_str(), config, error);
  std::remove(path.c_str());
  return status;
}

// yaml-cpp builds function-local static tables the first time it meets a construct (here a flow
// sequence and the validation path); CppUTest would count that one-time allocation as a leak of
// whichever test comes first, so parse such a document once before the tests run.
const bool g_yaml_statics_built = [] {
  DaemonConfig config;
  Message error;
  load_text("version: 1\nhal: v4l2\nv4l2:\n  devices: [/dev/video0]\n", config, error);
  validate_daemon_config(config, false, error);
  load_text("version: 1\nlibcamera: {}\n", config, error);
  return true;
}();

}  // namespace

// Threads allocate and free in other threads than the test's: CppUTest's leak table is not
// thread-safe, so its new/delete bookkeeping is off for this group (the heap counter still counts).
TEST_GROUP(SpscRing) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(SpscRing, FifoAndRefusesWhenFull) {
  SpscRing<int, 3> ring;
  int v = 0;
  CHECK(!ring.pop(v));
  CHECK(ring.push(1));
  CHECK(ring.push(2));
  CHECK(ring.push(3));
  CHECK(ring.full());
  CHECK(!ring.push(4));
  CHECK(ring.pop(v));
  LONGS_EQUAL(1, v);
  CHECK(ring.push(4));
  for (int expect = 2; expect <= 4; ++expect) {
    CHECK(ring.pop(v));
    LONGS_EQUAL(expect, v);
  }
  CHECK(!ring.pop(v));
}

TEST(SpscRing, TwoThreadsKeepOrderAndLoseNothing) {
  static SpscRing<std::uint32_t, 4> ring;
  // Many laps of the 4 slots: every yield is a system call under qemu, so fewer there.
  static const std::uint32_t kCount = static_cast<std::uint32_t>(test::test_count(50000, 5000));
  std::thread producer([] {
    for (std::uint32_t i = 1; i <= kCount; ++i)
      while (!ring.push(i)) std::this_thread::yield();
  });
  std::uint32_t expect = 1;
  bool in_order = true;
  while (expect <= kCount) {
    std::uint32_t v;
    if (!ring.pop(v)) {
      std::this_thread::yield();
      continue;
    }
    in_order = in_order && v == expect;
    ++expect;
  }
  producer.join();
  CHECK(in_order);
}

TEST_GROUP(LatencyHistogram) {};

TEST(LatencyHistogram, MedianP99AndMaxOfKnownSamples) {
  static LatencyHistogram h;
  // 1..100 ms: median 50 ms (rank 50), 99th percentile 99 ms, max 100 ms.
  for (int ms = 1; ms <= 100; ++ms) h.record(static_cast<std::uint64_t>(ms) * 1000000ull + 3000);
  const LatencySummary s = h.summary();
  UNSIGNED_LONGLONGS_EQUAL(100, s.count);
  DOUBLES_EQUAL(50.01, s.median_ms, 1e-9);  // upper edge of the 10 us bin holding 50.003 ms
  DOUBLES_EQUAL(99.01, s.p99_ms, 1e-9);
  DOUBLES_EQUAL(100.003, s.max_ms, 1e-9);
}

TEST(LatencyHistogram, EmptyAndOverflow) {
  static LatencyHistogram h;
  LONGS_EQUAL(0, h.summary().count);
  h.record(5000000000ull);  // 5 s: beyond the last bin
  const LatencySummary s = h.summary();
  DOUBLES_EQUAL(5000.0, s.max_ms, 1e-9);
  CHECK(s.p99_ms <= s.max_ms);
  CHECK(s.p99_ms >= 999.0);
}

TEST_GROUP(DaemonConfig) {
  DaemonConfig config;
  Message error;
};

TEST(DaemonConfig, TheExampleIsValid) {
  const std::string path = std::string(MOCCD_SOURCE_DIR) + "/config/moccd-trackd.example.yaml";
  CHECK_TEXT(ok(load_daemon_config(path.c_str(), config, error)), error.c_str());
  CHECK(config.hal == HalKind::kV4l2);
  LONGS_EQUAL(3, config.v4l2.camera_count);
  STRCMP_EQUAL("/dev/video2", config.v4l2.cameras[1].device);
  LONGS_EQUAL(640, config.v4l2.cameras[2].width);
  UNSIGNED_LONGS_EQUAL(30, config.v4l2.interval_denominator);
  DOUBLES_EQUAL(0.27, config.person.forearm_length, 0);
  DOUBLES_EQUAL(1.65, config.initial_pose[kBeta2], 0);
  LONGS_EQUAL(3, config.tracker.model_count);
  CHECK(config.tracker.models[0] == MotionModel::kConstantAcceleration);
  CHECK(config.parallel_instances);
  LONGS_EQUAL(48, config.tracker.moccd.samples_per_camera);
  STRCMP_EQUAL("/etc/moccd/moccd.key", config.key_file);
  LONGS_EQUAL(500, config.stall_timeout_ms);
  LONGS_EQUAL(30, config.camera_back_sets);
  // The example states the camera screen's defaults.
  DOUBLES_EQUAL(hal::kDefaultMinTileCorrelation, config.screen.min_tile_correlation, 0);
  // No max_skew_ms: the screen follows the pairing, half the 33.3 ms interval at 30 fps.
  UNSIGNED_LONGLONGS_EQUAL(0, config.screen.max_skew_ns);
  UNSIGNED_LONGLONGS_EQUAL(16666666, configured_pairing_tolerance_ns(config));
  CHECK_TEXT(ok(validate_daemon_config(config, false, error)), error.c_str());
}

namespace {

// A sensor head's configuration with two V4L2 cameras at `fps`, `health` (YAML lines) and more
// keys of the v4l2 section (`v4l2_extra`, YAML lines).
std::string sensor_config(int fps, const std::string& health = "", const std::string& v4l2_extra = "") {
  return "version: 1\nhal: v4l2\nv4l2:\n  devices: [/dev/video0, /dev/video1]\n  fps: " +
         std::to_string(fps) + "\n" + v4l2_extra +
         "rig: /etc/moccd/rig.yaml\nperson: {forearm_length: 0.27, hand_length: 0.19}\n"
         "initial_pose: [-0.2, 0.0, 1.2, 0.0, 0.0, 0.0, 0.0, 0.045, 0.042]\n"
         "output: {key_file: /etc/moccd/moccd.key}\n" +
         (health.empty() ? "" : "health:\n" + health);
}

}  // namespace

// Without health.max_skew_ms the camera screen takes the capture's pairing tolerance, half the
// frame interval: at 5 fps a camera 60 ms out of phase is paired, and the screen keeps it.
TEST(DaemonConfig, TheScreenFollowsThePairingToleranceOfTheFrameRate) {
  const struct {
    int fps;
    std::uint64_t tolerance_ns;
  } rates[] = {{5, 100000000}, {15, 33333333}, {30, 16666666}};
  for (const auto& rate : rates) {
    DaemonConfig c;
    CHECK_TEXT(ok(load_text(sensor_config(rate.fps), c, error)), error.c_str());
    CHECK_TEXT(ok(validate_daemon_config(c, false, error)), error.c_str());
    UNSIGNED_LONGLONGS_EQUAL(0, c.screen.max_skew_ns);
    UNSIGNED_LONGLONGS_EQUAL(rate.tolerance_ns, configured_pairing_tolerance_ns(c));
    const hal::CameraScreen screen(c.screen, configured_pairing_tolerance_ns(c));
    UNSIGNED_LONGLONGS_EQUAL(rate.tolerance_ns, screen.config().max_skew_ns);
  }
  // A configured pairing tolerance wins over the rate; the file HAL's comes from its sequence.
  config.hal = HalKind::kV4l2;
  config.v4l2.tolerance_ns = 5000000;
  UNSIGNED_LONGLONGS_EQUAL(5000000, configured_pairing_tolerance_ns(config));
  config.hal = HalKind::kFile;
  UNSIGNED_LONGLONGS_EQUAL(0, configured_pairing_tolerance_ns(config));
}

// Cameras on a common trigger pair far tighter than half a period: the config says so, and the
// screen's default and its refusal follow that tolerance.
TEST(DaemonConfig, APairingToleranceFromTheConfigSetsTheScreen) {
  const std::string tolerance = "  pairing_tolerance_ms: 2\n";
  CHECK_TEXT(ok(load_text(sensor_config(5, "", tolerance), config, error)), error.c_str());
  UNSIGNED_LONGLONGS_EQUAL(2000000, config.v4l2.tolerance_ns);
  UNSIGNED_LONGLONGS_EQUAL(2000000, configured_pairing_tolerance_ns(config));
  CHECK_TEXT(ok(validate_daemon_config(config, false, error)), error.c_str());
  // 5 ms would be refused at 5 fps without the key (half a period: 100 ms); with it, it is wider.
  CHECK_TEXT(ok(load_text(sensor_config(5, "  max_skew_ms: 5\n", tolerance), config, error)), error.c_str());
  CHECK_TEXT(ok(validate_daemon_config(config, false, error)), error.c_str());
  CHECK(ok(load_text(sensor_config(5, "  max_skew_ms: 1\n", tolerance), config, error)));
  CHECK(!ok(validate_daemon_config(config, false, error)));
  STRCMP_CONTAINS("tighter than the capture's pairing tolerance of 2 ms", error.c_str());

  CHECK_TEXT(ok(load_text("version: 1\nlibcamera:\n  cameras: [any]\n  pairing_tolerance_ms: 0.5\n", config, error)),
             error.c_str());
  UNSIGNED_LONGLONGS_EQUAL(500000, config.libcamera.tolerance_ns);
  CHECK(!ok(load_text("version: 1\nv4l2:\n  pairing_tolerance_ms: 0\n", config, error)));
  STRCMP_CONTAINS("v4l2.pairing_tolerance_ms", error.c_str());
  CHECK(!ok(load_text("version: 1\nlibcamera:\n  cameras: [any]\n  pairing_tolerance_ms: soon\n", config, error)));
  STRCMP_CONTAINS("libcamera.pairing_tolerance_ms", error.c_str());
}

// A device that stamps the end of the frame: the config gives exposure plus readout, which the
// V4L2 backend takes off those stamps. Negative or unreadable offsets are refused by name.
TEST(DaemonConfig, AnEndOfFrameOffsetReachesTheV4l2Backend) {
  CHECK_TEXT(ok(load_text("version: 1\nv4l2:\n  eof_offset_ms: 33.3\n", config, error)), error.c_str());
  UNSIGNED_LONGLONGS_EQUAL(33300000, config.v4l2.eof_to_start_of_exposure_ns);
  // Without the key, end-of-frame stamps are kept as they come: the offset is the sensor's.
  UNSIGNED_LONGLONGS_EQUAL(0, DaemonConfig{}.v4l2.eof_to_start_of_exposure_ns);
  CHECK(!ok(load_text("version: 1\nv4l2:\n  eof_offset_ms: -1\n", config, error)));
  STRCMP_CONTAINS("v4l2.eof_offset_ms", error.c_str());
  CHECK(!ok(load_text("version: 1\nv4l2:\n  eof_offset_ms: late\n", config, error)));
  STRCMP_CONTAINS("v4l2.eof_offset_ms", error.c_str());
}

// An explicit health.max_skew_ms tighter than the pairing would leave a camera that reconnects
// out of phase out for good: refused, saying so. As wide as the pairing or wider is allowed.
TEST(DaemonConfig, AMaxSkewTighterThanThePairingIsRefused) {
  CHECK(ok(load_text(sensor_config(5, "  max_skew_ms: 20\n"), config, error)));
  UNSIGNED_LONGLONGS_EQUAL(20000000, config.screen.max_skew_ns);
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(validate_daemon_config(config, false, error)));
  STRCMP_CONTAINS("health.max_skew_ms: 20 ms is tighter than the capture's pairing tolerance of 100 ms",
                  error.c_str());
  STRCMP_CONTAINS("reconnects out of phase", error.c_str());
  for (const char* allowed : {"  max_skew_ms: 100\n", "  max_skew_ms: 250\n"}) {
    DaemonConfig c;
    CHECK(ok(load_text(sensor_config(5, allowed), c, error)));
    CHECK_TEXT(ok(validate_daemon_config(c, false, error)), error.c_str());
  }
  DaemonConfig at30;
  CHECK(ok(load_text(sensor_config(30, "  max_skew_ms: 20\n"), at30, error)));
  CHECK_TEXT(ok(validate_daemon_config(at30, false, error)), error.c_str());
  // The source's own tolerance (a replay's sequence, a negotiated rate) is checked alike.
  CHECK(!ok(check_max_skew(at30, 33333333, error)));
  STRCMP_CONTAINS("33.3 ms", error.c_str());
  CHECK(ok(check_max_skew(at30, 16666666, error)));
}

TEST(DaemonConfig, UnknownKeyIsNamed) {
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument),
              static_cast<int>(load_text("version: 1\ntracker:\n  moccd:\n    gamma9: 1\n", config, error)));
  STRCMP_CONTAINS("tracker.moccd.gamma9: unknown key", error.c_str());
  CHECK(!ok(load_text("version: 1\noutput:\n  port: 5\n", config, error)));
  STRCMP_CONTAINS("output.port: unknown key", error.c_str());
}

TEST(DaemonConfig, ValuesOutOfRangeAreNamed) {
  CHECK(!ok(load_text("version: 1\ntracker:\n  tracking_confirmation: 1.5\n", config, error)));
  STRCMP_CONTAINS("tracker.tracking_confirmation: must be in [0, 1]", error.c_str());
  CHECK(!ok(load_text("version: 1\ntracker:\n  filters: [cv, cv]\n", config, error)));
  STRCMP_CONTAINS("tracker.filters: a model appears twice", error.c_str());
  CHECK(!ok(load_text("version: 1\ntracker:\n  filters: [cx]\n", config, error)));
  STRCMP_CONTAINS("tracker.filters", error.c_str());
  CHECK(!ok(load_text("version: 1\ninitial_pose: [1, 2, 3]\n", config, error)));
  STRCMP_CONTAINS("initial_pose: must be a list of 9 numbers", error.c_str());
  CHECK(!ok(load_text("version: 1\nhealth:\n  stall_timeout_ms: fast\n", config, error)));
  STRCMP_CONTAINS("health.stall_timeout_ms: must be an integer", error.c_str());
  CHECK(!ok(load_text("version: 1\nhealth:\n  camera_back_sets: 0\n", config, error)));
  STRCMP_CONTAINS("health.camera_back_sets: must be in [1, 100000]", error.c_str());
  CHECK(!ok(load_text("version: 1\nhealth:\n  min_image_structure: 1.5\n", config, error)));
  STRCMP_CONTAINS("health.min_image_structure", error.c_str());
  CHECK(!ok(load_text("version: 1\nhealth:\n  max_skew_ms: 0\n", config, error)));
  STRCMP_CONTAINS("health.max_skew_ms", error.c_str());
  CHECK(!ok(load_text("version: 1\nfile:\n  faults:\n    - {kind: melt}\n", config, error)));
  STRCMP_CONTAINS("file.faults[0].kind", error.c_str());
  CHECK(!ok(load_text("version: 2\n", config, error)));
  STRCMP_CONTAINS("version: must be 1", error.c_str());
  CHECK(!ok(load_text("hal: file\n", config, error)));
  STRCMP_CONTAINS("version", error.c_str());
}

TEST(DaemonConfig, TrackerLossKeysReachTheTracker) {
  CHECK_TEXT(ok(load_text("version: 1\ntracker:\n  max_weak_seconds: 1.25\n  coast_frames: 4\n"
                          "  reinitialisation: coarse_pose\n",
                          config, error)),
             error.c_str());
  DOUBLES_EQUAL(1.25, config.tracker.max_weak_seconds, 0);
  LONGS_EQUAL(4, config.tracker.coast_frames);
  CHECK(config.tracker.reinitialisation == Reinitialisation::kCoarsePose);
  // 0 is allowed: every weak fit is lost.
  CHECK_TEXT(ok(load_text("version: 1\ntracker:\n  max_weak_seconds: 0\n", config, error)), error.c_str());
  DOUBLES_EQUAL(0.0, config.tracker.max_weak_seconds, 0);
  CHECK(!ok(load_text("version: 1\ntracker:\n  max_weak_seconds: 61\n", config, error)));
  STRCMP_CONTAINS("tracker.max_weak_seconds", error.c_str());
  CHECK(!ok(load_text("version: 1\ntracker:\n  max_weak_seconds: -0.1\n", config, error)));
  STRCMP_CONTAINS("tracker.max_weak_seconds", error.c_str());
  CHECK(!ok(load_text("version: 1\ntracker:\n  reinitialisation: last\n", config, error)));
  STRCMP_CONTAINS("tracker.reinitialisation: must be last_good or coarse_pose", error.c_str());
}

TEST(DaemonConfig, TheHandOutlineReachesTheTracker) {
  CHECK_TEXT(ok(load_text("version: 1\n", config, error)), error.c_str());
  CHECK(config.tracker.moccd.hand_outline == HandOutline::kPaper);
  CHECK_TEXT(ok(load_text("version: 1\ntracker:\n  moccd:\n    hand_outline: pointing\n", config, error)),
             error.c_str());
  CHECK(config.tracker.moccd.hand_outline == HandOutline::kPointing);
  CHECK(!ok(load_text("version: 1\ntracker:\n  moccd:\n    hand_outline: flat\n", config, error)));
  STRCMP_CONTAINS("tracker.moccd.hand_outline: must be paper or pointing", error.c_str());
}

TEST(DaemonConfig, RigFormats) {
  CHECK(ok(load_text("version: 1\nrig_format: opencv\nrig: [/c/a.yml, /c/b.yml]\nopencv_board_view: 3\n",
                     config, error)));
  CHECK(config.rig_format == RigFormat::kOpenCv);
  LONGS_EQUAL(2, config.opencv_file_count);
  STRCMP_EQUAL("/c/b.yml", config.opencv_files[1]);
  LONGS_EQUAL(3, config.opencv_board_view);
  CHECK(ok(load_text("version: 1\nrig_format: kalibr\nrig: /c/camchain.yaml\n", config, error)));
  CHECK(config.rig_format == RigFormat::kKalibr);
  STRCMP_EQUAL("/c/camchain.yaml", config.rig_file);
  CHECK(!ok(load_text("version: 1\nrig_format: matlab\n", config, error)));
  STRCMP_CONTAINS("rig_format", error.c_str());
}

TEST(DaemonConfig, SyntaxErrorsGiveTheLine) {
  LONGS_EQUAL(static_cast<int>(Status::kFormatError),
              static_cast<int>(load_text("version: 1\ntracker: [\n", config, error)));
  STRCMP_CONTAINS("line", error.c_str());
}

TEST(DaemonConfig, OversizedFileIsRefused) {
  std::string big = "version: 1\n";
  while (big.size() <= kMaxConfigFileBytes) big += "# padding padding padding padding padding\n";
  CHECK(!ok(load_text(big, config, error)));
  STRCMP_CONTAINS("larger than", error.c_str());
}

TEST(DaemonConfig, SensorHeadNeedsRigPersonPoseAndKey) {
  CHECK(ok(load_text("version: 1\nhal: v4l2\nv4l2:\n  devices: [/dev/video0]\n", config, error)));
  CHECK(!ok(validate_daemon_config(config, false, error)));
  STRCMP_CONTAINS("output.key_file", error.c_str());
  std::snprintf(config.key_file, sizeof config.key_file, "/etc/moccd/moccd.key");
  CHECK(!ok(validate_daemon_config(config, false, error)));
  STRCMP_CONTAINS("rig", error.c_str());
  CHECK(ok(validate_daemon_config(config, true, error)));  // a replay brings them
  CHECK(!ok(load_text("version: 1\nlibcamera: {}\n", config, error)));
  STRCMP_CONTAINS("libcamera", error.c_str());
}

TEST_GROUP(Destination) {
  sockaddr_in addr{};
  Message error;
};

TEST(Destination, UnicastAddressAndPort) {
  CHECK(ok(parse_destination("127.0.0.1:47800", addr, error)));
  LONGS_EQUAL(47800, ntohs(addr.sin_port));
  UNSIGNED_LONGS_EQUAL(0x7F000001u, ntohl(addr.sin_addr.s_addr));
}

TEST(Destination, RefusesWhatIsNotOneController) {
  CHECK(!ok(parse_destination("127.0.0.1", addr, error)));
  CHECK(!ok(parse_destination("127.0.0.1:0", addr, error)));
  CHECK(!ok(parse_destination("127.0.0.1:70000", addr, error)));
  CHECK(!ok(parse_destination("localhost:5000", addr, error)));
  CHECK(!ok(parse_destination("255.255.255.255:5000", addr, error)));
  CHECK(!ok(parse_destination("239.1.2.3:5000", addr, error)));
  STRCMP_CONTAINS("unicast", error.c_str());
  CHECK(!ok(parse_destination("0.0.0.0:5000", addr, error)));
}

TEST_GROUP(Session) {
  std::string path = temp_path("session");
  Message error;
  void teardown() override { std::remove(path.c_str()); }
};

TEST(Session, IncreasesAcrossStartsEvenWhenTheClockWentBack) {
  std::uint64_t first = 0, second = 0;
  CHECK(ok(next_session(path.c_str(), first, error)));
  CHECK(ok(next_session(path.c_str(), second, error)));
  CHECK(second > first);
  // A stored session from the future (the clock was reset since): the next one still exceeds it.
  write_file(path, "18000000000000000000\n");
  CHECK(ok(next_session(path.c_str(), second, error)));
  UNSIGNED_LONGLONGS_EQUAL(18000000000000000001ull, second);
  write_file(path, "garbage\n");
  CHECK(!ok(next_session(path.c_str(), second, error)));
}

// A NOTIFY_SOCKET of our own, as systemd would provide it.
class NotifySocket {
 public:
  NotifySocket() : path_(temp_path("notify")) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    std::remove(path_.c_str());
    CHECK(bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
    timeval tv{0, 200000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    setenv("NOTIFY_SOCKET", path_.c_str(), 1);
  }
  ~NotifySocket() {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    close(fd_);
    std::remove(path_.c_str());
  }
  // The next message, or "" after 200 ms.
  std::string next() {
    char buf[512];
    const ssize_t n = recv(fd_, buf, sizeof buf - 1, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  std::string path_;
  int fd_ = -1;
};

TEST_GROUP(SystemdNotifier) {};

TEST(SystemdNotifier, SpeaksTheNotifyProtocol) {
  NotifySocket socket;
  setenv("WATCHDOG_USEC", "300000", 1);
  SystemdNotifier notifier;
  notifier.init();
  UNSIGNED_LONGLONGS_EQUAL(150000000ull, notifier.watchdog_interval_ns());  // half of 300 ms
  notifier.ready();
  notifier.status("frames=1");
  notifier.watchdog();
  notifier.stopping();
  STRCMP_EQUAL("READY=1", socket.next().c_str());
  STRCMP_EQUAL("STATUS=frames=1", socket.next().c_str());
  STRCMP_EQUAL("WATCHDOG=1", socket.next().c_str());
  STRCMP_EQUAL("STOPPING=1", socket.next().c_str());
  UNSIGNED_LONGLONGS_EQUAL(4, notifier.sent());
}

TEST(SystemdNotifier, NoWatchdogOutsideSystemd) {
  unsetenv("NOTIFY_SOCKET");
  unsetenv("WATCHDOG_USEC");
  SystemdNotifier notifier;
  notifier.init();
  UNSIGNED_LONGLONGS_EQUAL(0, notifier.watchdog_interval_ns());
  notifier.ready();
  UNSIGNED_LONGLONGS_EQUAL(0, notifier.sent());
  UNSIGNED_LONGLONGS_EQUAL(0, notifier.failed());
}
