#include "libcamera_check.hpp"

#include <sys/resource.h>
#include <time.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "../check_log.hpp"
#include "heap_counter.hpp"
#include "libcamera/libcamera_capture.hpp"

namespace moccd {
namespace tools {
namespace {

// CPU time of the whole process (all threads, libcamera's included).
long process_cpu_ms() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return (usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) * 1000L +
         (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1000L;
}

std::uint64_t monotonic_ns() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::uint64_t>(t.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(t.tv_nsec);
}

// Writes VALUE into FILE for "FILE=VALUE".
bool write_setting(const char* setting) {
  const char* eq = std::strchr(setting, '=');
  if (eq == nullptr) return false;
  const std::string file(setting, eq);
  FILE* f = std::fopen(file.c_str(), "w");
  if (f == nullptr) return false;
  const bool written = std::fputs(eq + 1, f) >= 0;
  return std::fclose(f) == 0 && written;
}

}  // namespace

int run_libcamera_check(const char* label, int sets, const char* unplug) {
  CheckLog log;
  hal::LibcameraCaptureConfig config;
  config.camera_count = 1;  // vimc gives libcamera 0.0.3 one camera
  // libcamera 0.0.3's vimc pipeline wants multiples of 6 (its scaler triples the sensor's size).
  config.width = 600;
  config.height = 480;
  config.camera_timeout_ms = 3000;
  hal::LibcameraCapture capture(config);
  const std::uint64_t t_start = monotonic_ns();
  Status status = capture.start();
  if (!ok(status)) {
    std::printf("MOCCD_VM_RESULT %s FAIL start: %s: %s\n", label, status_name(status),
                capture.last_error().c_str());
    return 1;
  }
  const double start_ms = static_cast<double>(monotonic_ns() - t_start) / 1e6;
  std::printf("libcamera camera 0: %s: %s, frame rate %s\n", capture.camera_id(0),
              capture.stream_description(0), capture.frame_rate_set(0) ? "set" : "not settable");
  int got = 0;
  std::uint64_t last_stamp = 0;
  std::uint32_t last_sequence = 0;
  const std::uint64_t t0 = monotonic_ns();
  // libcamera allocates in its request cycle (see libcamera_capture.hpp): measured, not required.
  test::HeapCounter heap;
  for (int attempt = 0; attempt < 3 * sets && got < sets; ++attempt) {
    const hal::FrameSet* set = nullptr;
    status = capture.acquire(&set, 3000);
    if (!log.expect(status == Status::kOk, "acquire: %s: %s", status_name(status),
                    capture.last_error().c_str())) {
      continue;
    }
    const hal::CameraFrame& f = set->cameras[0];
    if (log.expect(f.present, "set %d: camera absent", got)) {
      const std::uint64_t now = monotonic_ns();
      log.expect(f.timestamp_ns <= now && now - f.timestamp_ns < 2000000000ull,
                 "SensorTimestamp %llu not within 2 s before now %llu",
                 static_cast<unsigned long long>(f.timestamp_ns), static_cast<unsigned long long>(now));
      if (got > 0) {
        log.expect(f.timestamp_ns > last_stamp, "timestamps not increasing");
        log.expect(f.sequence > last_sequence, "sequence %u after %u", f.sequence, last_sequence);
      }
      last_stamp = f.timestamp_ns;
      last_sequence = f.sequence;
      std::uint16_t lo = 0xffff, hi = 0;
      for (int y = 0; y < f.image.height; ++y) {
        for (int x = 0; x < f.image.width; ++x) {
          const std::uint16_t v = f.image.at(x, y);
          lo = v < lo ? v : lo;
          hi = v > hi ? v : hi;
        }
      }
      log.expect(hi > lo, "image is flat (%u)", hi);
      log.expect(hi <= f.image.max_value, "sample %u above max %u", hi, f.image.max_value);
      log.expect(f.image.width == 600 && f.image.height == 480, "image %dx%d", f.image.width,
                 f.image.height);
    }
    capture.release(set);
    ++got;
  }
  const std::uint64_t allocations = heap.allocations();
  const double seconds = static_cast<double>(monotonic_ns() - t0) / 1e9;
  log.expect(got == sets, "%d of %d sets", got, sets);

  // The camera removed under libcamera: without udev (as here) libcamera hears of no hot-unplug,
  // so Camera::disconnected never comes and no request completes: the backend's per-camera
  // timeout must say so, naming the camera.
  long unplug_ms = -1;
  if (unplug != nullptr) {
    log.expect(write_setting(unplug), "cannot write %s", unplug);
    const std::uint64_t t_unplug = monotonic_ns();
    const long cpu_before = process_cpu_ms();
    for (int i = 0; i < 50; ++i) {
      const hal::FrameSet* set = nullptr;
      status = capture.acquire(&set, 500);
      if (status == Status::kOk) {
        capture.release(set);
        continue;
      }
      if (status != Status::kTimeout ||
          std::strstr(capture.last_error().c_str(), "no frame set within") == nullptr)
        break;  // the acquire's own wait, not a camera fault: wait on
    }
    unplug_ms = static_cast<long>((monotonic_ns() - t_unplug) / 1000000ull);
    // A timeout, or a request libcamera cancelled because the gone device refused it.
    log.expect(status == Status::kTimeout || status == Status::kDeviceLost || status == Status::kIoError,
               "unplug: got %s: %s",
               status_name(status), capture.last_error().c_str());
    log.expect(std::strstr(capture.last_error().c_str(), capture.camera_id(0)) != nullptr,
               "unplug: message '%s' lacks the camera", capture.last_error().c_str());
    log.expect(unplug_ms <= config.camera_timeout_ms + 1000, "unplug: reported after %ld ms",
               unplug_ms);
    std::printf("libcamera unplug reported after %ld ms (process CPU %ld ms meanwhile): %s: %s\n",
                unplug_ms, process_cpu_ms() - cpu_before, status_name(status),
                capture.last_error().c_str());
  }
  const hal::CaptureStats stats = capture.stats();
  const auto print_result = [&](const char* extra) {
    std::printf(
        "MOCCD_VM_RESULT %s %s start_ms=%.1f sets=%d rate=%.1f/s dropped=%llu heap_per_set=%.1f%s%s%s\n",
        label, log.failures() == 0 ? "PASS" : "FAIL", start_ms, got, got / seconds,
        static_cast<unsigned long long>(stats.frames_dropped),
        got > 0 ? static_cast<double>(allocations) / got : 0.0, extra,
        log.failures() == 0 ? "" : " first_failure=", log.first());
    std::fflush(stdout);
  };
  // After a removal libcamera 0.0.3 cannot stop the camera: stop() keeps it (and says so) instead
  // of letting libcamera abort the process; the result line comes after stop(), so an abort fails.
  const std::uint64_t t_stop = monotonic_ns();
  capture.stop();
  const double stop_ms = static_cast<double>(monotonic_ns() - t_stop) / 1e6;
  if (unplug != nullptr) {
    log.expect(std::strstr(capture.last_error().c_str(), "kept until the process exits") != nullptr,
               "unplug: stop() did not keep the removed camera: '%s'", capture.last_error().c_str());
    std::printf("libcamera stopped after the unplug in %.1f ms: %s\n", stop_ms,
                capture.last_error().c_str());
  }
  char extra[64];
  if (unplug != nullptr) {
    std::snprintf(extra, sizeof extra, " unplug_ms=%ld stop_ms=%.1f", unplug_ms, stop_ms);
  } else {
    std::snprintf(extra, sizeof extra, " stop_ms=%.1f", stop_ms);
  }
  print_result(extra);
  return log.failures() == 0 ? 0 : 1;
}

}  // namespace tools
}  // namespace moccd
