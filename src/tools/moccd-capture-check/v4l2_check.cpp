#include "v4l2_check.hpp"

#include <linux/videodev2.h>
#include <time.h>

#include <cstdint>
#include <cstdio>
#include <cstring>

#include "check_log.hpp"
#include "device_controls.hpp"
#include "heap_counter.hpp"
#include "v4l2/v4l2_capture.hpp"

namespace moccd {
namespace tools {
namespace {

using hal::CaptureStats;
using hal::FrameSet;
using hal::V4l2Capture;
using hal::V4l2CaptureConfig;

std::uint64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(t.tv_nsec);
}

struct Tally {
  int sets = 0;
  int full = 0;
  std::int64_t max_skew_ns = 0;
  std::uint32_t last_sequence[3] = {};
  std::uint64_t last_stamp[3] = {};
  bool seen[3] = {};
  std::uint64_t gaps[3] = {};      // sequence gaps seen by this check
  std::uint64_t reported[3] = {};  // dropped_before the backend reported
};

// Checks one delivered set: timestamps, ordering, skew, pixel range, per-camera drop accounting.
void check_set(const FrameSet& set, const V4l2Capture& capture, Tally& tally, CheckLog& log) {
  ++tally.sets;
  if (set.present_count() == set.camera_count) ++tally.full;
  if (set.skew_ns > tally.max_skew_ns) tally.max_skew_ns = set.skew_ns;
  log.expect(static_cast<std::uint64_t>(set.skew_ns) <= capture.pairing_rules().tolerance_ns,
             "skew %lld ns above the tolerance", static_cast<long long>(set.skew_ns));
  const std::uint64_t now = monotonic_ns();
  for (int c = 0; c < set.camera_count; ++c) {
    const hal::CameraFrame& f = set.cameras[c];
    if (!f.present) continue;
    // Start of exposure: never after the frame is in our hands.
    log.expect(f.timestamp_ns <= now && now - f.timestamp_ns < 2000000000ull,
               "camera %d timestamp %llu not within 2 s before now %llu (CLOCK_MONOTONIC)", c,
               static_cast<unsigned long long>(f.timestamp_ns), static_cast<unsigned long long>(now));
    if (tally.seen[c]) {
      log.expect(f.timestamp_ns > tally.last_stamp[c], "camera %d timestamp %llu after %llu", c,
                 static_cast<unsigned long long>(f.timestamp_ns),
                 static_cast<unsigned long long>(tally.last_stamp[c]));
      log.expect(f.sequence > tally.last_sequence[c], "camera %d sequence %u after %u", c,
                 f.sequence, tally.last_sequence[c]);
      tally.gaps[c] += f.sequence - tally.last_sequence[c] - 1;
      tally.reported[c] += f.dropped_before;
    }
    tally.seen[c] = true;
    tally.last_sequence[c] = f.sequence;
    tally.last_stamp[c] = f.timestamp_ns;
    std::uint16_t lo = 0xffff, hi = 0;
    for (int y = 0; y < f.image.height; ++y) {
      for (int x = 0; x < f.image.width; ++x) {
        const std::uint16_t v = f.image.at(x, y);
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
      }
    }
    log.expect(hi <= f.image.max_value, "camera %d sample %u above max %u", c, hi, f.image.max_value);
    log.expect(hi > lo, "camera %d image is flat (%u)", c, hi);
    // vivid's colour bars reach 75 % of full scale: a 10- or 16-bit format must use its range.
    log.expect(hi > f.image.max_value / 2, "camera %d brightest sample %u of %u: range not used", c,
               hi, f.image.max_value);
  }
}

// Acquires until `count` sets arrived; non-ok statuses are failures unless `allowed` matches.
int capture_sets(V4l2Capture& capture, int count, Tally& tally, CheckLog& log) {
  int got = 0;
  for (int attempt = 0; attempt < count * 3 && got < count; ++attempt) {
    const FrameSet* set = nullptr;
    const Status status = capture.acquire(&set, 1000);
    if (!log.expect(status == Status::kOk, "acquire: %s: %s", status_name(status),
                    capture.last_error().c_str())) {
      continue;
    }
    check_set(*set, capture, tally, log);
    capture.release(set);
    ++got;
  }
  return got;
}

// Acquires until a non-ok status arrives (a fault), at most `limit` calls.
Status wait_for_fault(V4l2Capture& capture, int limit) {
  for (int i = 0; i < limit; ++i) {
    const FrameSet* set = nullptr;
    const Status status = capture.acquire(&set, 1000);
    if (status != Status::kOk) return status;
    capture.release(set);
  }
  return Status::kOk;
}

// Acquires until every camera is present again; returns the time it took, or -1.
long wait_for_full_set(V4l2Capture& capture, int limit_ms) {
  const std::uint64_t start = monotonic_ns();
  while (monotonic_ns() - start < static_cast<std::uint64_t>(limit_ms) * 1000000ull) {
    const FrameSet* set = nullptr;
    if (capture.acquire(&set, 500) != Status::kOk) continue;
    const bool full = set->present_count() == set->camera_count;
    capture.release(set);
    if (full) return static_cast<long>((monotonic_ns() - start) / 1000000ull);
  }
  return -1;
}

}  // namespace

int run_v4l2_check(const V4l2CheckOptions& options) {
  CheckLog log;
  V4l2CaptureConfig config;
  config.camera_count = 3;
  const std::uint32_t formats[3] = {V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_Y10, V4L2_PIX_FMT_Y16};
  for (int c = 0; c < 3; ++c) {
    config.set_device(c, options.devices[c]);
    config.cameras[c].fourcc = formats[c];
    config.cameras[c].width = 320;  // vivid's webcam input offers every rate at this size
    config.cameras[c].height = 180;
  }
  // vivid's devices run free, each from its own VIDIOC_STREAMON. Under emulation a STREAMON takes
  // about 20 ms, so the three streams start up to ~45 ms apart and stay so: with phases spread
  // over more than half a period, no three frames lie within the default tolerance. Three phases
  // always fit into 2/3 of a period, so a tolerance of 3/4 period pairs every instant. (A rig of
  // free-running sensors is in the same position; triggered sensors pair within microseconds.)
  config.interval_numerator = 1;
  config.interval_denominator = 15;
  config.tolerance_ns = 1000000000ull / 15 * 3 / 4;
  config.reopen_interval_ms = 200;
  // vivid stamps the end of frame as the fill time plus 9/10 of the frame period
  // (vivid-kthread-cap.c, cap_frame_eof_offset): that is its exposure, taken back here.
  config.eof_to_start_of_exposure_ns = 1000000000ull / 15 * 9 / 10;
  // What vivid refuses must be reported with the device, before anything streams.
  struct Refusal {
    const char* what;
    std::uint32_t fourcc;
    int width;
    std::uint32_t denominator;
    const char* expected;
  };
  const Refusal refusals[] = {
      {"format", V4L2_PIX_FMT_Y10P, 320, 15, "refused format"},  // vivid has no packed Y10
      {"size", V4L2_PIX_FMT_GREY, 333, 15, "refused format"},    // webcam sizes only
      {"rate", V4L2_PIX_FMT_GREY, 320, 1000, "refused frame interval"},
  };
  for (const Refusal& r : refusals) {
    V4l2CaptureConfig bad = config;
    bad.camera_count = 1;
    bad.cameras[0].fourcc = r.fourcc;
    bad.cameras[0].width = r.width;
    bad.interval_denominator = r.denominator;
    V4l2Capture refused(bad);
    const Status got = refused.start();
    log.expect(got == Status::kFormatError && std::strstr(refused.last_error().c_str(), r.expected) &&
                   std::strstr(refused.last_error().c_str(), options.devices[0]),
               "refused %s: %s: %s", r.what, status_name(got), refused.last_error().c_str());
    std::printf("refused %s reported: %s\n", r.what, refused.last_error().c_str());
  }

  V4l2Capture capture(config);
  const std::uint64_t start_ns = monotonic_ns();
  Status status = capture.start();
  if (!ok(status)) {
    std::printf("MOCCD_VM_RESULT %s FAIL start: %s: %s\n", options.label, status_name(status),
                capture.last_error().c_str());
    return 1;
  }
  const double start_ms = static_cast<double>(monotonic_ns() - start_ns) / 1e6;
  for (int c = 0; c < 3; ++c) {
    const hal::V4l2Camera& cam = capture.camera(c);
    std::printf("camera %d: %s %dx%d %s, %u bytes a line, %s, %.3f ms a frame\n", c,
                options.devices[c], cam.width(), cam.height(), cam.format()->name,
                static_cast<unsigned>(cam.bytes_per_line()),
                cam.multiplanar() ? "multi-planar" : "single-planar",
                static_cast<double>(cam.frame_interval_ns()) / 1e6);
    log.expect(cam.format()->fourcc == formats[c], "camera %d format", c);
    log.expect(cam.multiplanar() == options.expect_multiplanar, "camera %d planar API", c);
    log.expect(cam.frame_interval_ns() == 1000000000ull / 15, "camera %d frame interval", c);
  }

  // 1. Steady streaming: every set within the tolerance, most complete, no drops unreported.
  // vivid's first frames after STREAMON come irregularly under emulation: let them pass. Timing
  // jitter of the emulated CPU can still split an instant now and then, hence 80 %, not 100 %.
  Tally settle_start;
  capture_sets(capture, 5, settle_start, log);
  Tally steady;
  const std::uint64_t t0 = monotonic_ns();
  test::HeapCounter heap;
  capture_sets(capture, options.sets, steady, log);
  const std::uint64_t steady_allocations = heap.allocations();
  log.expect(steady_allocations == 0, "steady: %llu heap allocations",
             static_cast<unsigned long long>(steady_allocations));
  for (int c = 0; c < 3; ++c) {
    std::printf("camera %d: %s timestamps\n", c,
                capture.camera(c).end_of_frame_stamps() ? "end-of-frame" : "start-of-exposure");
  }
  const double seconds = static_cast<double>(monotonic_ns() - t0) / 1e9;
  log.expect(steady.sets == options.sets, "steady: %d of %d sets", steady.sets, options.sets);
  log.expect(steady.full * 5 >= options.sets * 4, "steady: %d of %d sets complete", steady.full,
             steady.sets);
  for (int c = 0; c < 3; ++c) {
    log.expect(steady.gaps[c] == steady.reported[c], "steady: camera %d gaps %llu, reported %llu", c,
               static_cast<unsigned long long>(steady.gaps[c]),
               static_cast<unsigned long long>(steady.reported[c]));
  }

  // 2. Drops: vivid withholds a share of camera 2's buffers; the sequence gaps must be reported.
  DeviceControls drops(options.devices[2]);
  log.expect(drops.set("Percentage of Dropped Buffers", 40), "cannot set vivid's drop control");
  Tally dropping;
  const CaptureStats before = capture.stats();
  capture_sets(capture, options.sets, dropping, log);
  drops.set("Percentage of Dropped Buffers", 0);
  drops.close();
  // A gap between delivered frames is a frame the driver dropped or one left unpaired.
  const std::uint64_t dropped = capture.stats().frames_dropped - before.frames_dropped +
                                capture.stats().unpaired_frames - before.unpaired_frames;
  log.expect(dropping.gaps[2] > 0, "drops: no sequence gap on camera 2");
  log.expect(dropping.gaps[2] == dropping.reported[2],
             "drops: camera 2 gaps %llu, dropped_before %llu",
             static_cast<unsigned long long>(dropping.gaps[2]),
             static_cast<unsigned long long>(dropping.reported[2]));
  log.expect(dropped >= dropping.gaps[2], "drops: stats count %llu below the gaps %llu",
             static_cast<unsigned long long>(dropped),
             static_cast<unsigned long long>(dropping.gaps[2]));

  // 3. Unplug camera 1: reported with its path, the others go on, it comes back once reopened.
  heap.restart();
  DeviceControls unplug(options.devices[1]);
  log.expect(unplug.set("Disconnect", 1), "cannot press vivid's Disconnect");
  unplug.close();  // vivid reconnects once every handle is closed
  status = wait_for_fault(capture, 20);
  log.expect(status == Status::kDeviceLost, "unplug: got %s", status_name(status));
  log.expect(std::strstr(capture.last_error().c_str(), options.devices[1]) != nullptr,
             "unplug: message '%s' lacks the device", capture.last_error().c_str());
  std::printf("unplug reported: %s: %s\n", status_name(status), capture.last_error().c_str());
  const long unplug_back_ms = wait_for_full_set(capture, 5000);
  log.expect(unplug_back_ms >= 0, "unplug: camera 1 not back within 5 s");

  // 4. A fatal streaming error (vb2 queue error) on camera 0: EIO, then reopened.
  DeviceControls fatal(options.devices[0]);
  log.expect(fatal.set("Inject Fatal Streaming Error", 1), "cannot inject vivid's fatal error");
  fatal.close();
  status = wait_for_fault(capture, 20);
  log.expect(status == Status::kIoError, "fatal error: got %s", status_name(status));
  std::printf("fatal error reported: %s: %s\n", status_name(status), capture.last_error().c_str());
  const long fatal_back_ms = wait_for_full_set(capture, 5000);
  log.expect(fatal_back_ms >= 0, "fatal error: camera 0 not back within 5 s");

  // 5. Camera 2 falls silent (vivid keeps every buffer): a timeout naming it after
  // camera_timeout_ms while the others go on; it resumes once frames come again.
  DeviceControls silent(options.devices[2]);
  log.expect(silent.set("Percentage of Dropped Buffers", 100), "cannot silence camera 2");
  const std::uint64_t silent_ns = monotonic_ns();
  status = wait_for_fault(capture, 40);
  const long timeout_ms = static_cast<long>((monotonic_ns() - silent_ns) / 1000000ull);
  log.expect(status == Status::kTimeout, "silent camera: got %s", status_name(status));
  log.expect(std::strstr(capture.last_error().c_str(), options.devices[2]) != nullptr,
             "silent camera: message '%s' lacks the device", capture.last_error().c_str());
  // The timeout runs from camera 2's last frame, which may come up to a frame before the control.
  log.expect(timeout_ms >= config.camera_timeout_ms - 200 && timeout_ms < config.camera_timeout_ms + 1000,
             "silent camera: reported after %ld ms, timeout %d ms", timeout_ms, config.camera_timeout_ms);
  std::printf("silent camera reported after %ld ms: %s: %s\n", timeout_ms, status_name(status),
              capture.last_error().c_str());
  silent.set("Percentage of Dropped Buffers", 0);
  silent.close();
  const long silent_back_ms = wait_for_full_set(capture, 5000);
  log.expect(silent_back_ms >= 0, "silent camera: camera 2 not back within 5 s");

  // 6. A reopen that fails: camera 0's next VIDIOC_STREAMON is refused, then a fatal error closes
  // it; the first reopen fails quietly, a later one brings it back (so not before two intervals).
  DeviceControls refuse(options.devices[0]);
  log.expect(refuse.set("Inject VIDIOC_STREAMON Error", 1), "cannot inject a STREAMON error");
  log.expect(refuse.set("Inject Fatal Streaming Error", 1), "cannot inject vivid's fatal error");
  refuse.close();
  status = wait_for_fault(capture, 20);
  log.expect(status == Status::kIoError, "failed reopen: got %s", status_name(status));
  const long retry_back_ms = wait_for_full_set(capture, 5000);
  log.expect(retry_back_ms >= 2 * config.reopen_interval_ms,
             "failed reopen: camera 0 back after %ld ms, before a second attempt", retry_back_ms);

  // 7. A requeue the driver refuses (VIDIOC_QBUF fails on camera 2): an I/O error naming the
  // device and the call, then the camera reopened.
  DeviceControls qbuf(options.devices[2]);
  log.expect(qbuf.set("Inject VIDIOC_QBUF Error", 1), "cannot inject a QBUF error");
  qbuf.close();
  status = wait_for_fault(capture, 20);
  log.expect(status == Status::kIoError && std::strstr(capture.last_error().c_str(), "VIDIOC_QBUF") &&
                 std::strstr(capture.last_error().c_str(), options.devices[2]),
             "refused requeue: got %s: %s", status_name(status), capture.last_error().c_str());
  std::printf("refused requeue reported: %s: %s\n", status_name(status), capture.last_error().c_str());
  const long qbuf_back_ms = wait_for_full_set(capture, 5000);
  log.expect(qbuf_back_ms >= 0, "refused requeue: camera 2 not back within 5 s");

  // 8. After the faults, steady streaming again.
  // vivid's first frames after a STREAMON come irregularly under emulation: let them pass.
  Tally settle;
  capture_sets(capture, 10, settle, log);
  Tally after;
  capture_sets(capture, 20, after, log);
  log.expect(after.full >= 16, "after faults: %d of 20 sets complete", after.full);
  const std::uint64_t fault_allocations = heap.allocations();
  log.expect(fault_allocations == 0, "faults and reopening: %llu heap allocations",
             static_cast<unsigned long long>(fault_allocations));
  capture.stop();

  const CaptureStats stats = capture.stats();
  std::printf(
      "MOCCD_VM_RESULT %s %s start_ms=%.1f sets=%llu full_steady=%d/%d rate=%.1f/s "
      "max_skew_us=%lld drops_seen=%llu drops_counted=%llu errors=%llu unplug_back_ms=%ld "
      "fatal_back_ms=%ld timeout_ms=%ld silent_back_ms=%ld retry_back_ms=%ld qbuf_back_ms=%ld "
      "heap_steady=%llu heap_faults=%llu%s%s\n",
      options.label, log.failures() == 0 ? "PASS" : "FAIL", start_ms,
      static_cast<unsigned long long>(stats.sets_delivered), steady.full, steady.sets,
      steady.sets / seconds, static_cast<long long>(steady.max_skew_ns / 1000),
      static_cast<unsigned long long>(dropping.gaps[2]), static_cast<unsigned long long>(dropped),
      static_cast<unsigned long long>(stats.errors), unplug_back_ms, fatal_back_ms, timeout_ms,
      silent_back_ms, retry_back_ms, qbuf_back_ms,
      static_cast<unsigned long long>(steady_allocations),
      static_cast<unsigned long long>(fault_allocations), log.failures() == 0 ? "" : " first_failure=", log.first());
  return log.failures() == 0 ? 0 : 1;
}

}  // namespace tools
}  // namespace moccd
