// The libcamera backend's request-completion handling (hal/libcamera/completed_requests.hpp) fed
// the outcomes vimc cannot produce: failed frames and cancelled requests, beside completed ones, a
// disconnect, a silent camera and a refused requeue, on a rig of three cameras. Checks what the
// backend reports (status, the camera's id, counters), that the other cameras go on, which
// requests go back to libcamera, and no heap in the steady state.
#include <linux/videodev2.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <thread>

#include "heap_counter.hpp"
#include "libcamera/completed_requests.hpp"

#include <CppUTest/TestHarness.h>

using moccd::Message;
using moccd::Status;
using moccd::hal::CaptureStats;
using moccd::hal::CompletedRequests;
using moccd::hal::FramePool;
using moccd::hal::FrameSet;
using moccd::hal::PairingMode;
using moccd::hal::PairingRules;
using moccd::hal::RequestCamera;
using moccd::hal::RequestOutcome;
using moccd::hal::RequestRequeue;
using moccd::test::HeapCounter;

namespace {

constexpr int kCameras = 3;
constexpr int kBuffers = 4;
constexpr int kWidth = 8;
constexpr int kHeight = 4;
constexpr std::uint64_t kMs = 1000000ull;
constexpr std::uint64_t kPeriod = 33 * kMs;
const char* const kIds[kCameras] = {"/base/cam@10", "/base/cam@1a", "/base/cam@36"};

// Records what goes back to libcamera; refuses a camera's requeues on request.
class FakeRequeue : public RequestRequeue {
 public:
  bool requeue(int camera, int buffer) override {
    ++count[camera];
    last_buffer[camera] = buffer;
    return camera != refuse_camera;
  }
  int count[kCameras] = {};
  int last_buffer[kCameras] = {-1, -1, -1};
  int refuse_camera = -1;
};

RequestOutcome frame(int buffer, std::uint32_t sequence, std::uint64_t timestamp_ns,
                     RequestOutcome::Kind kind = RequestOutcome::Kind::kFrame) {
  RequestOutcome o;
  o.kind = kind;
  o.buffer = buffer;
  o.sequence = sequence;
  o.timestamp_ns = timestamp_ns;
  o.bytes_used = static_cast<std::size_t>(kWidth) * kHeight;
  return o;
}

}  // namespace

TEST_GROUP(LibcameraCompletedRequests) {
  // Buffer b of camera c holds the grey value 10 * c + b + 1 everywhere.
  std::uint8_t memory[kCameras][kBuffers][kWidth * kHeight] = {};
  FramePool pool;
  FakeRequeue requeue;
  CompletedRequests requests;
  Message error;
  CaptureStats stats;

  void start(int camera_timeout_ms = 1000) {
    RequestCamera cameras[kCameras];
    int widths[kCameras];
    int heights[kCameras];
    for (int c = 0; c < kCameras; ++c) {
      cameras[c].id = kIds[c];
      cameras[c].format = moccd::hal::find_grey_format(V4L2_PIX_FMT_GREY);
      cameras[c].stride = kWidth;
      cameras[c].buffer_count = kBuffers;
      for (int b = 0; b < kBuffers; ++b) {
        std::memset(memory[c][b], 10 * c + b + 1, sizeof memory[c][b]);
        cameras[c].buffers[b] = memory[c][b];
      }
      widths[c] = kWidth;
      heights[c] = kHeight;
    }
    CHECK(moccd::ok(pool.allocate(kCameras, widths, heights, error)));
    PairingRules rules;
    rules.mode = PairingMode::kTimestamp;
    rules.tolerance_ns = kPeriod / 2;
    rules.partner_timeout_ns = 2 * kPeriod;
    rules.min_cameras = 2;
    requests.reset(kCameras, cameras, rules, camera_timeout_ms, pool, requeue);
    requests.started();
  }

  // start(), then the first instant (frame 0 of every camera) delivered and given back.
  void start_past_the_first_set(int camera_timeout_ms = 1000) {
    start(camera_timeout_ms);
    complete_instant(0);
    const FrameSet* set = nullptr;
    CHECK(requests.acquire(&set, 100, error, stats) == Status::kOk);
    pool.give_back(set);
  }

  // Frame `sequence` of every camera in `cameras` (a bit mask), 1 ms apart.
  void complete_instant(std::uint32_t sequence, unsigned cameras = 7u) {
    for (int c = 0; c < kCameras; ++c) {
      if ((cameras >> c) & 1u) {
        requests.complete(c, frame(static_cast<int>(sequence % kBuffers), sequence,
                                   1000 * kMs + sequence * kPeriod + static_cast<std::uint64_t>(c) * kMs));
      }
    }
  }
};

TEST(LibcameraCompletedRequests, FramesArePairedConvertedAndRequeuedWithoutHeap) {
  start();
  constexpr int kSets = 40;
  HeapCounter heap;
  int bad_sets = 0;
  for (std::uint32_t s = 0; s < kSets; ++s) {
    complete_instant(s);
    const FrameSet* set = nullptr;
    const Status status = requests.acquire(&set, 100, error, stats);
    if (status != Status::kOk || set == nullptr) {
      ++bad_sets;
      continue;
    }
    for (int c = 0; c < kCameras; ++c) {
      const moccd::hal::CameraFrame& f = set->cameras[c];
      const std::uint16_t want = static_cast<std::uint16_t>(10 * c + static_cast<int>(s % kBuffers) + 1);
      if (!f.present || f.sequence != s || f.image.at(kWidth - 1, kHeight - 1) != want ||
          f.image.max_value != 255 || f.dropped_before != 0)
        ++bad_sets;
    }
    if (set->skew_ns != static_cast<std::int64_t>(2 * kMs)) ++bad_sets;
    pool.give_back(set);
  }
  LONGS_EQUAL(0, heap.allocations());
  LONGS_EQUAL(0, bad_sets);
  for (int c = 0; c < kCameras; ++c) {
    LONGS_EQUAL(kSets, requeue.count[c]);
    LONGS_EQUAL((kSets - 1) % kBuffers, requeue.last_buffer[c]);
  }
  UNSIGNED_LONGLONGS_EQUAL(kSets, stats.sets_delivered);
  UNSIGNED_LONGLONGS_EQUAL(0, stats.errors);
  UNSIGNED_LONGLONGS_EQUAL(0, stats.frames_dropped);
}

TEST(LibcameraCompletedRequests, AFailedFrameIsADropAndTheCameraGoesOn) {
  start_past_the_first_set();
  // Frame 1 of camera 1 failed (FrameMetadata::FrameError): its instant's set goes out without it.
  complete_instant(1, 5u);
  requests.complete(1, frame(1, 1, 1000 * kMs + kPeriod + kMs, RequestOutcome::Kind::kFrameError));
  const FrameSet* set = nullptr;
  CHECK(requests.acquire(&set, 100, error, stats) == Status::kOk);
  CHECK(set->cameras[0].present);
  CHECK_FALSE(set->cameras[1].present);
  CHECK(set->cameras[2].present);
  pool.give_back(set);
  UNSIGNED_LONGLONGS_EQUAL(1, stats.frames_dropped);
  UNSIGNED_LONGLONGS_EQUAL(1, stats.incomplete_sets);
  LONGS_EQUAL(2, requeue.count[1]);  // the failed frame's request went back
  LONGS_EQUAL(1, requeue.last_buffer[1]);
  // The next frame of camera 1 is there again and carries the loss.
  complete_instant(2);
  CHECK(requests.acquire(&set, 100, error, stats) == Status::kOk);
  CHECK(set->cameras[1].present);
  LONGS_EQUAL(1, set->cameras[1].dropped_before);
  LONGS_EQUAL(0, set->cameras[0].dropped_before);
  pool.give_back(set);
  UNSIGNED_LONGLONGS_EQUAL(0, stats.errors);
}

TEST(LibcameraCompletedRequests, ACancelledRequestIsReportedOnceNamingTheCameraAndTheOthersGoOn) {
  start_past_the_first_set();
  // libcamera could not queue camera 1's request to its device: it comes back cancelled.
  complete_instant(1, 5u);
  RequestOutcome cancelled;
  cancelled.kind = RequestOutcome::Kind::kCancelled;
  cancelled.buffer = 1;
  requests.complete(1, cancelled);
  const FrameSet* set = nullptr;
  CHECK(requests.acquire(&set, 100, error, stats) == Status::kIoError);
  CHECK(set == nullptr);
  CHECK_TEXT(std::strstr(error.c_str(), kIds[1]) != nullptr, error.c_str());
  CHECK_TEXT(std::strstr(error.c_str(), "cancelled") != nullptr, error.c_str());
  UNSIGNED_LONGLONGS_EQUAL(1, stats.errors);
  // Cameras 0 and 2 go on without it, without another error and without heap.
  HeapCounter heap;
  int bad_sets = 0;
  for (std::uint32_t s = 1; s < 10; ++s) {
    if (s > 1) complete_instant(s, 5u);
    const Status status = requests.acquire(&set, 100, error, stats);
    if (status != Status::kOk) {
      ++bad_sets;
      continue;
    }
    if (!set->cameras[0].present || set->cameras[1].present || !set->cameras[2].present ||
        set->cameras[0].sequence != s)
      ++bad_sets;
    pool.give_back(set);
  }
  LONGS_EQUAL(0, heap.allocations());
  LONGS_EQUAL(0, bad_sets);
  UNSIGNED_LONGLONGS_EQUAL(1, stats.errors);
  LONGS_EQUAL(1, requeue.count[1]);  // the cancelled request stayed here
  LONGS_EQUAL(10, requeue.count[0]);
}

TEST(LibcameraCompletedRequests, ADisconnectARefusedRequeueAndASilentCameraNameTheirCamera) {
  start_past_the_first_set(60);
  const FrameSet* set = nullptr;
  requests.disconnect(0);
  CHECK(requests.acquire(&set, 100, error, stats) == Status::kDeviceLost);
  CHECK_TEXT(std::strstr(error.c_str(), kIds[0]) != nullptr, error.c_str());
  requeue.refuse_camera = 2;
  complete_instant(1, 6u);
  CHECK(requests.acquire(&set, 100, error, stats) == Status::kIoError);
  CHECK_TEXT(std::strstr(error.c_str(), kIds[2]) != nullptr, error.c_str());
  CHECK_TEXT(std::strstr(error.c_str(), "cannot queue") != nullptr, error.c_str());
  // Camera 1 alone is still expected; silent past its 60 ms it is reported once.
  Status status = Status::kOk;
  for (int i = 0; i < 10 && std::strstr(error.c_str(), "no frame for") == nullptr; ++i)
    status = requests.acquire(&set, 50, error, stats);
  CHECK(status == Status::kTimeout);
  CHECK_TEXT(std::strstr(error.c_str(), kIds[1]) != nullptr, error.c_str());
  CHECK_TEXT(std::strstr(error.c_str(), "no frame for 60 ms") != nullptr, error.c_str());
  UNSIGNED_LONGLONGS_EQUAL(3, stats.errors);
  // Afterwards only the acquire's own timeout, which counts no error.
  CHECK(requests.acquire(&set, 20, error, stats) == Status::kTimeout);
  CHECK_TEXT(std::strstr(error.c_str(), "no frame set within 20 ms") != nullptr, error.c_str());
  UNSIGNED_LONGLONGS_EQUAL(3, stats.errors);
}

TEST(LibcameraCompletedRequests, StoppableUnlessRemovedAndSilentOrDisconnected) {
  start();
  constexpr std::uint64_t kSilence = 30 * kMs;
  CHECK(requests.can_stop(0, false, kSilence));   // no device node gone: STREAMOFF works
  CHECK_FALSE(requests.can_stop(0, true, kSilence));  // a node gone and no frame in the silence
  // Frames completing during the wait (a streaming camera) show that its device is there.
  std::atomic<bool> done{false};
  std::thread libcamera_thread([&] {
    for (std::uint32_t s = 0; !done.load(); ++s) {
      requests.complete(1, frame(static_cast<int>(s % kBuffers), s, 1000 * kMs + s * kPeriod));
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  CHECK(requests.can_stop(1, true, 2000 * kMs));
  done.store(true);
  libcamera_thread.join();
  requests.disconnect(2);
  CHECK_FALSE(requests.can_stop(2, false, kSilence));  // libcamera 0.0.3 would not stop it
}
