// The whole daemon pipeline in this process: the file HAL replays a small sequence, the tracker
// runs, the output thread sends the authenticated stream to a socket of the test on 127.0.0.1.
// Checks: every frame published in order, no heap allocation in the steady state of all threads
// (status lines and systemd notifications included), and the service loop's watchdog and status.
#include <arpa/inet.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <atomic>
#include <string>
#include <thread>

#include "daemon/pipeline.hpp"
#include "daemon/service_loop.hpp"
#include "daemon/systemd_notifier.hpp"
#include "file/file_capture.hpp"
#include "moccd/io/sequence.hpp"
#include "heap_counter.hpp"
#include "pose_receiver.hpp"

#include <CppUTest/TestHarness.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>

using namespace moccd;
using namespace moccd::daemon;

namespace {

constexpr int kFrames = 40;

void write_text(const std::string& path, const std::string& text) {
  FILE* f = std::fopen(path.c_str(), "w");
  CHECK(f != nullptr);
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

// Three 160x120 cameras along +z at a bright band: enough for the pipeline, not a benchmark.
std::string make_sequence(const char* name, int frames) {
  const std::string dir = std::string("/tmp/moccd_pipeline_") + std::to_string(getpid()) + "_" + name;
  mkdir(dir.c_str(), 0700);
  std::string rig = "version: 1\ncameras:\n";
  const char* offsets[3] = {"0.2", "0.0", "-0.2"};
  for (int c = 0; c < 3; ++c) {
    rig += "  - name: cam" + std::to_string(c) +
           "\n    resolution: [160, 120]\n    intrinsics: [150.0, 150.0, 79.5, 59.5]\n"
           "    distortion: [0, 0, 0, 0, 0]\n    T_cam_world: [1, 0, 0, " + offsets[c] +
           ", 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  }
  write_text(dir + "/rig.yaml", rig);
  write_text(dir + "/sequence.yaml",
             "version: 1\nname: pipeline\nframes: " + std::to_string(frames) +
                 "\nfps: 25\nforearm_length: 0.27\nhand_length: 0.19\n"
                 "init: [-0.2, 0.0, 1.2, 0.0, 0.0, 0.0, 0.0, 0.045, 0.042]\n");
  for (int c = 0; c < 3; ++c) {
    const std::string cam = dir + "/cam" + std::to_string(c);
    mkdir(cam.c_str(), 0700);
    for (int f = 0; f < frames; ++f) {
      // Read noise of +-2 grey levels, different in every frame as a real sensor's: the pipeline
      // takes an image that repeats the camera's previous one exactly for a frozen camera.
      std::uint32_t noise = 2654435761u * static_cast<std::uint32_t>(f * 3 + c + 1);
      std::string image = "P5\n160 120\n255\n";
      for (int y = 0; y < 120; ++y) {
        for (int x = 0; x < 160; ++x) {
          noise = noise * 1664525u + 1013904223u;
          const int level = (y >= 50 && y < 70 ? 200 : 60) + static_cast<int>((noise >> 24) % 5) - 2;
          image.push_back(static_cast<char>(level));
        }
      }
      char path[512];
      frame_image_path(dir.c_str(), c, f, path, sizeof path);
      FILE* out = std::fopen(path, "wb");
      std::fwrite(image.data(), 1, image.size(), out);
      std::fclose(out);
    }
  }
  return dir;
}

void remove_sequence(const std::string& dir, int frames) {
  for (int c = 0; c < 3; ++c) {
    const std::string cam = dir + "/cam" + std::to_string(c);
    for (int f = 0; f < frames; ++f) {
      char path[512];
      frame_image_path(dir.c_str(), c, f, path, sizeof path);
      std::remove(path);
    }
    rmdir(cam.c_str());
  }
  std::remove((dir + "/rig.yaml").c_str());
  std::remove((dir + "/sequence.yaml").c_str());
  rmdir(dir.c_str());
}

StreamKey test_key() {
  StreamKey key;
  for (int i = 0; i < 32; ++i) key.bytes[i] = static_cast<std::uint8_t>(0xA0 + i);
  return key;
}

// The controller's end: the test's receiver (tests/support/pose_receiver.hpp) and what it saw.
struct Controller {
  moccd::test::PoseReceiver receiver{test_key()};
  std::uint64_t accepted = 0, in_order = 0, shutdowns = 0;
  std::uint64_t next_frame = 0, frames_in_order = 0;
  std::uint64_t camera_lost = 0, stalled = 0;
  std::uint64_t alerts_not_lost = 0;  // alerts that did not say lost without a valid pose
  std::uint64_t last_alert_frame = 0;
  std::uint64_t results = 0, last_result_frame = 0, last_result_publish_ns = 0;
  // The first stall alert after a result: that result's frame, and the time between the two.
  bool stall_seen = false;
  std::uint64_t stall_after_frame = 0, stall_gap_ns = 0;

  Controller() { CHECK(receiver.port() != 0); }

  // Reads whatever has arrived; allocates nothing.
  void drain() {
    receiver.drain([this](const PoseDatagram& pose) {
      ++accepted;
      if (pose.sequence == accepted) ++in_order;
      if (pose.alert == static_cast<std::uint8_t>(StreamAlert::kShutdown)) ++shutdowns;
      if (pose.alert == static_cast<std::uint8_t>(StreamAlert::kCameraLost)) ++camera_lost;
      if (pose.alert == static_cast<std::uint8_t>(StreamAlert::kTrackingStalled)) {
        ++stalled;
        if (!stall_seen && results > 0) {
          stall_seen = true;
          stall_after_frame = last_result_frame;
          stall_gap_ns = pose.publish_ns - last_result_publish_ns;
        }
      }
      if (pose.alert == 0) {
        ++results;
        last_result_frame = pose.frame_index;
        last_result_publish_ns = pose.publish_ns;
      }
      if (pose.alert != 0) {
        if (pose.state != 2 || pose.pose_valid) ++alerts_not_lost;
        last_alert_frame = pose.frame_index;
      }
      if (pose.alert == 0 && pose.frame_index == next_frame) {
        ++frames_in_order;
        ++next_frame;
      }
    });
  }
};

void sleep_ms(int ms) {
  timespec t{0, static_cast<long>(ms) * 1000000L};
  nanosleep(&t, nullptr);
}

// A capture source in front of another that passes every call on; the test sources below change
// only what they are about.
class ForwardingSource : public hal::CaptureSource {
 public:
  explicit ForwardingSource(hal::CaptureSource& inner) : inner_(inner) {}
  int camera_count() const override { return inner_.camera_count(); }
  Status start() override { return inner_.start(); }
  Status acquire(const hal::FrameSet** frames, int timeout_ms) override { return inner_.acquire(frames, timeout_ms); }
  void release(const hal::FrameSet* frames) override { inner_.release(frames); }
  void stop() override { inner_.stop(); }
  const Message& last_error() const override { return inner_.last_error(); }
  std::uint64_t pairing_tolerance_ns() const override { return inner_.pairing_tolerance_ns(); }
  hal::CaptureStats stats() const override { return inner_.stats(); }

 protected:
  hal::CaptureSource& inner_;
};

// A capture source that passes on the first `frames` sets of another and then goes silent, as a
// camera whose cable was pulled: acquire() times out until the pipeline stops. With
// camera_timeout, the first of those timeouts is a backend's per-camera timeout, as the V4L2 and
// libcamera backends report one: it counts a source error and names the camera.
class SilentAfter : public ForwardingSource {
 public:
  SilentAfter(hal::CaptureSource& inner, int frames, bool camera_timeout)
      : ForwardingSource(inner), left_(frames), camera_timeout_(camera_timeout) {}
  Status acquire(const hal::FrameSet** frames, int timeout_ms) override {
    if (left_ == 0) {
      sleep_ms(timeout_ms);
      if (camera_timeout_ && !timeout_reported_) {
        timeout_reported_ = true;
        error_.set("cam1: no frame for %d ms", timeout_ms);
      }
      return Status::kTimeout;
    }
    const Status status = inner_.acquire(frames, timeout_ms);
    if (ok(status)) --left_;
    return status;
  }
  const Message& last_error() const override { return timeout_reported_ ? error_ : inner_.last_error(); }
  hal::CaptureStats stats() const override {
    hal::CaptureStats stats = inner_.stats();
    stats.errors += timeout_reported_ ? 1 : 0;
    return stats;
  }

 private:
  int left_;
  bool camera_timeout_;
  bool timeout_reported_ = false;
  Message error_;
};

// A source that stamps each set as a live camera would, on this machine's CLOCK_MONOTONIC at the
// moment it is acquired, moved by offset_ns: behind (a real exposure) or ahead (a camera whose
// clock, or whose end-of-frame offset, is wrong).
class Restamped : public ForwardingSource {
 public:
  Restamped(hal::CaptureSource& inner, std::int64_t offset_ns) : ForwardingSource(inner), offset_ns_(offset_ns) {}
  Status acquire(const hal::FrameSet** frames, int timeout_ms) override {
    const Status status = inner_.acquire(frames, timeout_ms);
    if (ok(status) && *frames != nullptr) {
      // The set lives in the file HAL's own (mutable) pool; only the interface hands it out const.
      hal::FrameSet& set = const_cast<hal::FrameSet&>(**frames);
      set.timestamp_ns = static_cast<std::uint64_t>(static_cast<std::int64_t>(monotonic_ns()) + offset_ns_);
      for (int c = 0; c < set.camera_count; ++c) set.cameras[c].timestamp_ns = set.timestamp_ns;
    }
    return status;
  }

 private:
  std::int64_t offset_ns_;
};

struct Fixture {
  std::string dir;
  std::unique_ptr<DaemonConfig> config{new DaemonConfig};
  std::unique_ptr<hal::FileCapture> source;
  std::unique_ptr<SilentAfter> silent;
  std::unique_ptr<Restamped> restamped;
  // make_unique's new, not the one CppUTest's leak macros rewrite (malloc based): the Pipeline is
  // over-aligned and needs the aligned operator new that its delete pairs with.
  std::unique_ptr<Pipeline> pipeline = std::make_unique<Pipeline>();
  Controller controller;
  Message error;
  int passes = 1;  // > 1: the replay loops over the sequence this many times
  bool live = false;             // stamped as a live camera (Restamped), latency from capture
  std::int64_t stamp_offset_ns = 0;  // of the live stamps from the moment of acquisition

  // silent_after >= 0: the source goes silent after that many sets; camera_timeout: and reports
  // that as a per-camera timeout once.
  void init(const char* name, Pacing pacing, bool parallel, int silent_after = -1,
            bool camera_timeout = false) {
    dir = make_sequence(name, kFrames);
    config->hal = HalKind::kFile;
    config->pacing = pacing;
    config->parallel_instances = parallel;
    std::snprintf(config->destination, sizeof config->destination, "127.0.0.1:%d", controller.receiver.port());
    hal::FileCaptureConfig file;
    file.sequence_dir = dir;
    file.playback = pacing == Pacing::kRecordedRate ? hal::PlaybackMode::kRecordedRate
                                                    : hal::PlaybackMode::kAsFastAsPossible;
    file.loop = passes > 1;
    file.passes = static_cast<std::uint64_t>(passes);
    source.reset(new hal::FileCapture(file));
    CHECK_TEXT(ok(source->init_status()), source->last_error().c_str());
    hal::CaptureSource* input = source.get();
    if (silent_after >= 0) {
      silent.reset(new SilentAfter(*source, silent_after, camera_timeout));
      input = silent.get();
    }
    if (live) {
      restamped.reset(new Restamped(*input, stamp_offset_ns));
      input = restamped.get();
    }
    CHECK_TEXT(ok(pipeline->init(*config, *input, live, source->rig(), source->sequence().person,
                                 source->sequence().init, test_key(), 77, error)),
               error.c_str());
  }
  ~Fixture() {
    pipeline.reset();
    if (!dir.empty()) remove_sequence(dir, kFrames);
  }
};

// systemd's end of NOTIFY_SOCKET: a thread that reads and counts every message at once (a full
// socket would block the sender, as it would with a hung systemd). Allocates nothing while it runs.
class NotifyListener {
 public:
  explicit NotifyListener(const char* name)
      : path_(std::string("/tmp/moccd_notify_") + std::to_string(getpid()) + "_" + name) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    std::remove(path_.c_str());
    CHECK(bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
    timeval tv{0, 20000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    setenv("NOTIFY_SOCKET", path_.c_str(), 1);
    thread_ = std::thread([this] { read_loop(); });
  }
  ~NotifyListener() { stop(); }
  void stop() {
    if (!thread_.joinable()) return;
    quit_.store(true);
    thread_.join();
    unsetenv("NOTIFY_SOCKET");
    close(fd_);
    std::remove(path_.c_str());
  }
  std::atomic<int> ready{0}, watchdog{0}, status{0}, stopping{0};

 private:
  void read_loop() {
    while (!quit_.load()) receive(0);
    // Everything sent before stop() is queued in the socket: count it too, or a loaded machine
    // loses the last notification (STOPPING=1) to the race between sender and quit_.
    while (receive(MSG_DONTWAIT)) {
    }
  }
  // One datagram; false when none was waiting.
  bool receive(int flags) {
    char buf[512];
    const ssize_t n = recv(fd_, buf, sizeof buf - 1, flags);
    if (n <= 0) return false;
    buf[n] = '\0';
    if (std::strcmp(buf, "READY=1") == 0) ++ready;
    if (std::strcmp(buf, "WATCHDOG=1") == 0) ++watchdog;
    if (std::strncmp(buf, "STATUS=frames=", 14) == 0) ++status;
    if (std::strcmp(buf, "STOPPING=1") == 0) ++stopping;
    return true;
  }
  std::string path_;
  int fd_ = -1;
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace

// Threads allocate and free in other threads than the test's: CppUTest's leak table is not
// thread-safe, so its new/delete bookkeeping is off for this group (the heap counter still counts).
TEST_GROUP(DaemonPipeline) {
  void setup() override { MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads(); }
  void teardown() override { MemoryLeakWarningPlugin::restoreNewDeleteOverloads(); }
};

TEST(DaemonPipeline, EveryFrameInOrderAndNoHeapInTheSteadyState) {
  Fixture fx;
  fx.init("heap", Pacing::kLockstep, true);
  // No health.max_skew_ms: the screen follows the file HAL, half the 25 fps sequence's interval.
  UNSIGNED_LONGLONGS_EQUAL(20000000, fx.pipeline->screen_max_skew_ns());
  // A notify socket is present so that the keep-alive and status path really sends.
  NotifyListener listener("heap");
  SystemdNotifier notifier;
  notifier.init();

  CHECK_TEXT(ok(fx.pipeline->start(fx.error)), fx.error.c_str());
  // Warm-up: the first frames (first reads, first fits) may touch lazily allocated state.
  while (fx.pipeline->snapshot().poses_published < 5 && !fx.pipeline->finished()) sleep_ms(1);
  CHECK(!fx.pipeline->finished());
  std::uint64_t allocations = 0;
  {
    test::HeapCounter heap;
    char line[512];
    while (!fx.pipeline->finished()) {
      fx.controller.drain();
      fx.pipeline->format_status(line, sizeof line);
      notifier.status(line);
      if (fx.pipeline->alive()) notifier.watchdog();
      sleep_ms(2);
    }
    allocations = heap.allocations();
  }
  fx.pipeline->join();
  listener.stop();
  fx.controller.drain();

  LONGS_EQUAL(0, allocations);
  CHECK(notifier.sent() > 0);
  CHECK(listener.status.load() > 0);
  const PipelineSnapshot s = fx.pipeline->snapshot();
  UNSIGNED_LONGLONGS_EQUAL(kFrames, s.frames_captured);
  UNSIGNED_LONGLONGS_EQUAL(kFrames, s.frames_tracked);
  UNSIGNED_LONGLONGS_EQUAL(0, s.frames_dropped);
  UNSIGNED_LONGLONGS_EQUAL(0, s.frozen_images);  // every frame has its own noise
  UNSIGNED_LONGLONGS_EQUAL(kFrames, s.poses_published);
  UNSIGNED_LONGLONGS_EQUAL(kFrames, s.latency.count);
  UNSIGNED_LONGLONGS_EQUAL(kFrames + 1 + s.alerts_sent, s.sequence);
  UNSIGNED_LONGLONGS_EQUAL(s.sequence, fx.controller.accepted);
  UNSIGNED_LONGLONGS_EQUAL(fx.controller.accepted, fx.controller.in_order);
  UNSIGNED_LONGLONGS_EQUAL(kFrames, fx.controller.frames_in_order);
  UNSIGNED_LONGLONGS_EQUAL(1, fx.controller.shutdowns);
  UNSIGNED_LONGLONGS_EQUAL(0, fx.controller.receiver.verifier().rejected());
  CHECK(s.latency.median_ms > 0);
  CHECK(s.latency.median_ms <= s.latency.p99_ms);
  CHECK(s.latency.p99_ms <= s.latency.max_ms);
}

// Live timestamps: the latency runs from capture. A camera 30 ms behind adds its 30 ms; a camera
// stamping a second ahead of this machine (a wrong clock or end-of-frame offset) must not wrap
// the unsigned latency to 2^64 ns: those frames are counted and measured from acquisition.
TEST(DaemonPipeline, LiveLatencyRunsFromCaptureAndAStampAheadIsCountedNotWrapped) {
  for (const std::int64_t offset_ms : {-30, 1000}) {
    Fixture fx;
    fx.live = true;
    fx.stamp_offset_ns = offset_ms * 1000000;
    fx.init(offset_ms < 0 ? "behind" : "ahead", Pacing::kLockstep, false);
    CHECK_TEXT(ok(fx.pipeline->start(fx.error)), fx.error.c_str());
    while (!fx.pipeline->finished()) {
      fx.controller.drain();
      sleep_ms(1);
    }
    fx.pipeline->join();
    const PipelineSnapshot s = fx.pipeline->snapshot();
    UNSIGNED_LONGLONGS_EQUAL(kFrames, s.latency.count);
    if (offset_ms < 0) {
      UNSIGNED_LONGLONGS_EQUAL(0, s.stamps_ahead);
      CHECK(s.latency.median_ms >= 30.0);
    } else {
      UNSIGNED_LONGLONGS_EQUAL(kFrames, s.stamps_ahead);
      CHECK(s.latency.median_ms > 0);
    }
    // The camera's lag plus a second of slack for a loaded machine; a wrapped one is 1.8e13 ms.
    const double bound_ms = (offset_ms < 0 ? -offset_ms : 0) + 1000.0;
    CHECK_TEXT(s.latency.max_ms < bound_ms, std::to_string(s.latency.max_ms).c_str());
    char line[512];
    fx.pipeline->format_status(line, sizeof line);
    STRCMP_CONTAINS((" stamps_ahead=" + std::to_string(s.stamps_ahead)).c_str(), line);
  }
}

TEST(DaemonPipeline, ServiceLoopKeepsTheWatchdogFedAndStopsOnRequest) {
  Fixture fx;
  // No frame of this replay is a stall, however slow the machine (sanitizers, emulator): the test
  // is about keep-alives while frames flow. Stalls have their own test.
  fx.config->stall_timeout_ms = 60000;
  fx.init("service", Pacing::kRecordedRate, false);
  NotifyListener listener("service");
  constexpr std::uint64_t kWatchdogUs = 100000;  // 100 ms: a keep-alive due every 50 ms
  constexpr std::uint64_t kStatusMs = 200;
  setenv("WATCHDOG_USEC", std::to_string(kWatchdogUs).c_str(), 1);
  SystemdNotifier notifier;
  notifier.init();
  CHECK_TEXT(ok(fx.pipeline->start(fx.error)), fx.error.c_str());
  notifier.ready();
  FILE* log = std::fopen("/dev/null", "w");
  // 40 frames at 25 fps: about 1.6 s of replay, to its end (a slow machine drops frames, as a
  // busy tracker does with cameras, but the sequence's time is the same).
  const std::uint64_t begin = monotonic_ns();
  run_service(*fx.pipeline, notifier, -1, static_cast<int>(kStatusMs), log);
  const std::uint64_t run_us = (monotonic_ns() - begin) / 1000;
  std::fclose(log);
  listener.stop();
  unsetenv("WATCHDOG_USEC");
  LONGS_EQUAL(1, listener.ready.load());
  LONGS_EQUAL(1, listener.stopping.load());
  // systemd's contract: at least one keep-alive per WATCHDOG_USEC for as long as the service ran
  // (the loop sends one every half interval, so this allows for scheduling delays).
  CHECK(run_us >= 1500000);
  CHECK_TEXT(static_cast<std::uint64_t>(listener.watchdog.load()) >= run_us / kWatchdogUs,
             ("keep-alives " + std::to_string(listener.watchdog.load()) + " in " +
              std::to_string(run_us / 1000) + " ms").c_str());
  // A status line every 200 ms; at least one per 400 ms.
  CHECK(static_cast<std::uint64_t>(listener.status.load()) >= run_us / (2 * kStatusMs * 1000));
  // The replay ran to its end: every set was captured and either tracked and published or dropped
  // while the tracker was busy; the stream ends with the shutdown datagram.
  const PipelineSnapshot s = fx.pipeline->snapshot();
  UNSIGNED_LONGLONGS_EQUAL(kFrames, s.frames_captured);
  UNSIGNED_LONGLONGS_EQUAL(s.frames_captured, s.frames_tracked + s.frames_dropped);
  UNSIGNED_LONGLONGS_EQUAL(s.frames_tracked, s.poses_published);
  CHECK(s.frames_tracked > 0);
  fx.controller.drain();
  UNSIGNED_LONGLONGS_EQUAL(s.sequence, fx.controller.accepted);
  UNSIGNED_LONGLONGS_EQUAL(1, fx.controller.shutdowns);
  CHECK(fx.controller.frames_in_order > 0);
}

TEST(DaemonPipeline, ASilentSourceIsReportedAsCameraLostOncePerStallPeriod) {
  constexpr int kDelivered = 5;
  constexpr int kStallMs = 250;
  constexpr int kSilenceMs = 2000;
  Fixture fx;
  fx.config->stall_timeout_ms = kStallMs;
  fx.init("silent", Pacing::kLockstep, false, kDelivered);
  CHECK_TEXT(ok(fx.pipeline->start(fx.error)), fx.error.c_str());
  // Every delivered set tracked and published, however long that takes (the test's timeout is the
  // safety net); the silence is timed from there.
  while (fx.pipeline->snapshot().poses_published < kDelivered) sleep_ms(1);
  const std::uint64_t begin = monotonic_ns();
  const std::uint64_t alerts_before = fx.pipeline->snapshot().alerts_sent;
  int not_alive = 0;
  while (monotonic_ns() - begin < kSilenceMs * 1000000ull) {
    // The threads idle, they do not hang: the watchdog keeps being fed while the stream says lost.
    if (!fx.pipeline->alive()) ++not_alive;
    sleep_ms(10);
  }
  const std::uint64_t alerts = fx.pipeline->snapshot().alerts_sent - alerts_before;
  const std::uint64_t window_ms = (monotonic_ns() - begin) / 1000000ull;
  fx.pipeline->request_stop();
  fx.pipeline->join();
  fx.controller.drain();
  LONGS_EQUAL(0, not_alive);
  // Once per stall period while it lasts: more than a period apart, so at most one per period of
  // the window and one more; at least 3 in 2 s leaves room for a loaded machine's scheduling.
  CHECK_TEXT(alerts >= 3 && alerts <= window_ms / kStallMs + 1,
             ("alerts in " + std::to_string(window_ms) + " ms of silence: " + std::to_string(alerts)).c_str());
  CHECK(fx.controller.camera_lost >= alerts);
  // Each says lost with no valid pose, at the last frame the stream carried.
  UNSIGNED_LONGLONGS_EQUAL(0, fx.controller.alerts_not_lost);
  UNSIGNED_LONGLONGS_EQUAL(kDelivered - 1, fx.controller.last_alert_frame);
  UNSIGNED_LONGLONGS_EQUAL(kDelivered, fx.controller.frames_in_order);
  UNSIGNED_LONGLONGS_EQUAL(1, fx.controller.shutdowns);
  UNSIGNED_LONGLONGS_EQUAL(fx.pipeline->snapshot().sequence, fx.controller.accepted);
  UNSIGNED_LONGLONGS_EQUAL(fx.controller.accepted, fx.controller.in_order);
}

// A backend's per-camera timeout is a camera fault: the stream says camera lost at once, not only
// when the stall rule fires (here it cannot: the stall timeout is a minute), and the summary counts
// it as a capture error. A source that only stays silent, without such a report, raises nothing in
// the same time: the acquire's own timeout is not a fault.
TEST(DaemonPipeline, ACameraTimeoutOfTheSourceRaisesCameraLostAtOnce) {
  constexpr int kDelivered = 5;
  constexpr int kWindowMs = 600;
  for (const bool camera_timeout : {true, false}) {
    Fixture fx;
    fx.config->stall_timeout_ms = 60000;
    fx.init(camera_timeout ? "camera_timeout" : "plain_timeout", Pacing::kLockstep, false, kDelivered,
            camera_timeout);
    CHECK_TEXT(ok(fx.pipeline->start(fx.error)), fx.error.c_str());
    while (fx.pipeline->snapshot().poses_published < kDelivered) sleep_ms(1);
    const std::uint64_t begin = monotonic_ns();
    while (monotonic_ns() - begin < kWindowMs * 1000000ull) sleep_ms(10);
    const PipelineSnapshot snapshot = fx.pipeline->snapshot();
    fx.pipeline->request_stop();
    fx.pipeline->join();
    fx.controller.drain();
    const unsigned long long expected = camera_timeout ? 1 : 0;
    UNSIGNED_LONGLONGS_EQUAL(expected, snapshot.alerts_sent);
    UNSIGNED_LONGLONGS_EQUAL(expected, snapshot.capture_errors);
    UNSIGNED_LONGLONGS_EQUAL(expected, fx.controller.camera_lost);
    UNSIGNED_LONGLONGS_EQUAL(0, fx.controller.alerts_not_lost);
    UNSIGNED_LONGLONGS_EQUAL(kDelivered, fx.controller.frames_in_order);
    UNSIGNED_LONGLONGS_EQUAL(1, fx.controller.shutdowns);
  }
}

namespace {

// Blocks the tracking thread once, at the first frame from `at_frame` on that it is given (a busy
// tracker's sets are dropped, so frame at_frame itself may never come), until the test lets it go.
struct StallHook {
  std::uint64_t at_frame = 0;
  std::atomic<bool> blocked{false}, released{false};
  std::atomic<std::uint64_t> stuck_frame{0};
  static void call(void* context, std::uint64_t frame_index) {
    StallHook& self = *static_cast<StallHook*>(context);
    if (frame_index < self.at_frame || self.blocked.load()) return;
    self.stuck_frame.store(frame_index);
    self.blocked.store(true);
    while (!self.released.load()) sleep_ms(1);
  }
};

void sleep_until_ns(std::uint64_t deadline_ns) {
  while (monotonic_ns() < deadline_ns) sleep_ms(1);
}

}  // namespace

// The tracking thread really stuck, not a synthetic clock: a hook blocks it at frame 5 of a replay
// paced at the recorded 25 fps, as cameras deliver, while the service loop feeds systemd's
// watchdog. The stream must say lost (alert tracking stalled, no valid pose) once the stall timeout
// has passed, the keep-alive must be withheld while the thread is stuck, and both must come back
// when it goes on.
TEST(DaemonPipeline, AStuckTrackingThreadIsReportedLostAndWithholdsTheWatchdog) {
  constexpr int kStallMs = 300;
  constexpr std::uint64_t kAtFrame = 5;
  constexpr std::uint64_t kWatchdogUs = 100000;  // a keep-alive due every 50 ms
  // Frame sets must keep arriving until the stall is over: the alerts say camera lost once they
  // stop, and the tracker cannot be seen to go on. One pass lasts 1.6 s; a stall placed at frame 36
  // or 39 of it failed this test on the host, as a tracker slowed down by qemu on a loaded machine
  // reaches frame 5 late. Three passes last 4.8 s.
  constexpr int kPasses = 3;
  Fixture fx;
  fx.config->stall_timeout_ms = kStallMs;
  fx.passes = kPasses;
  fx.init("stall", Pacing::kRecordedRate, false);
  StallHook hook;
  hook.at_frame = kAtFrame;
  fx.pipeline->set_tracking_hook(&StallHook::call, &hook);
  NotifyListener listener("stall");
  setenv("WATCHDOG_USEC", std::to_string(kWatchdogUs).c_str(), 1);
  SystemdNotifier notifier;
  notifier.init();
  CHECK_TEXT(ok(fx.pipeline->start(fx.error)), fx.error.c_str());
  FILE* log = std::fopen("/dev/null", "w");
  std::thread service([&] { run_service(*fx.pipeline, notifier, -1, 1000, log); });

  while (!hook.blocked.load() && !fx.pipeline->finished()) {
    fx.controller.drain();
    sleep_ms(1);
  }
  if (!hook.blocked.load()) {
    service.join();
    std::fclose(log);
    listener.stop();
    unsetenv("WATCHDOG_USEC");
    FAIL("the replay ended before the tracking thread reached the stall frame");
  }
  const std::uint64_t blocked_ns = monotonic_ns();
  const int keepalives_before = listener.watchdog.load();
  // A loaded machine may have been slow enough for a stall alert before: only later ones count.
  fx.controller.drain();
  const std::uint64_t stalled_before = fx.controller.stalled;
  fx.controller.stall_seen = false;
  // Past the stall timeout plus the watchdog's tick and scheduling slack, the keep-alives stop.
  sleep_until_ns(blocked_ns + (kStallMs + 300) * 1000000ull);
  const int keepalives_stuck_begin = listener.watchdog.load();
  const bool alive_stuck_begin = fx.pipeline->alive();
  sleep_until_ns(blocked_ns + (kStallMs + 900) * 1000000ull);
  const int keepalives_stuck_end = listener.watchdog.load();
  const bool alive_stuck_end = fx.pipeline->alive();
  fx.controller.drain();
  const bool stall_reported_while_stuck = fx.controller.stall_seen;
  const std::uint64_t results_while_stuck = fx.controller.results;
  // Counted before the release: a tracker slowed by a loaded machine (qemu, sanitizers) may take
  // longer than the stall timeout for a frame afterwards, and that alert would be right.
  const std::uint64_t stalls_while_stuck = fx.controller.stalled - stalled_before;
  const std::uint64_t stuck_ms = (monotonic_ns() - blocked_ns) / 1000000;
  hook.released.store(true);

  service.join();
  std::fclose(log);
  listener.stop();
  unsetenv("WATCHDOG_USEC");
  fx.controller.drain();
  const PipelineSnapshot s = fx.pipeline->snapshot();

  // The stream: a stall alert while the thread was stuck, after the last result before the stuck
  // frame and no sooner than the stall timeout after it; lost, no valid pose.
  CHECK_TEXT(stall_reported_while_stuck, "no tracking-stalled datagram while the tracker was stuck");
  CHECK(fx.controller.stall_after_frame < hook.stuck_frame.load());
  CHECK_TEXT(fx.controller.stall_gap_ns >= kStallMs * 1000000ull,
             ("stall alert " + std::to_string(fx.controller.stall_gap_ns / 1000000) + " ms after the last result").c_str());
  UNSIGNED_LONGLONGS_EQUAL(0, fx.controller.alerts_not_lost);
  // Once per stall period, not more: stuck_ms (about 1.2 s; more when the test thread woke late)
  // at 300 ms a period holds at most stuck_ms / 300 + 1 alerts.
  CHECK_TEXT(stalls_while_stuck >= 1 && stalls_while_stuck <= stuck_ms / kStallMs + 1,
             ("stall alerts while stuck: " + std::to_string(stalls_while_stuck) + " in " +
              std::to_string(stuck_ms) + " ms").c_str());
  // The watchdog: fed before, withheld while stuck, fed again after.
  CHECK(keepalives_before > 0);
  CHECK_FALSE(alive_stuck_begin);
  CHECK_FALSE(alive_stuck_end);
  LONGS_EQUAL_TEXT(keepalives_stuck_begin, keepalives_stuck_end, "keep-alives sent while the tracker was stuck");
  CHECK_TEXT(listener.watchdog.load() > keepalives_stuck_end, "no keep-alive after the tracker went on");
  // After the stall the frames flow again: the stuck frame and later ones are tracked and published
  // (the camera's frames meanwhile were dropped and counted), the stream ends with the shutdown.
  CHECK_TEXT(fx.controller.results > results_while_stuck, "no result after the tracker went on");
  UNSIGNED_LONGLONGS_EQUAL(kPasses * kFrames, s.frames_captured);
  UNSIGNED_LONGLONGS_EQUAL(s.frames_captured, s.frames_tracked + s.frames_dropped);
  CHECK(s.frames_dropped > 0);
  UNSIGNED_LONGLONGS_EQUAL(1, fx.controller.shutdowns);
  UNSIGNED_LONGLONGS_EQUAL(s.sequence, fx.controller.accepted);
  UNSIGNED_LONGLONGS_EQUAL(fx.controller.accepted, fx.controller.in_order);
}
