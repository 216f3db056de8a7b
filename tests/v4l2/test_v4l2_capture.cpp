// The V4L2 source against fake devices (fake_v4l2.hpp): negotiation, single- and multi-planar
// streaming, conversion, timestamps, pairing, drops, faults, reopening, and no heap after start.
#include <linux/videodev2.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fake_v4l2.hpp"
#include "heap_counter.hpp"
#include "v4l2/v4l2_capture.hpp"

#include <CppUTest/TestHarness.h>

using moccd::Status;
using moccd::hal::CameraFrame;
using moccd::hal::FrameSet;
using moccd::hal::PairingMode;
using moccd::hal::V4l2Capture;
using moccd::hal::V4l2CaptureConfig;
using moccd::test::FakeDeviceSpec;
using moccd::test::FakeV4l2;
using moccd::test::HeapCounter;

namespace {

constexpr std::uint64_t kMs = 1000000ull;
constexpr std::uint64_t kPeriod = 1000000000ull / 30;

FakeDeviceSpec device(int index, std::uint64_t phase_ns) {
  FakeDeviceSpec spec;
  spec.path = "/dev/video" + std::to_string(index);
  spec.phase_ns = phase_ns;
  return spec;
}

V4l2CaptureConfig config_for(int cameras) {
  V4l2CaptureConfig config;
  config.camera_count = cameras;
  for (int c = 0; c < cameras; ++c) {
    config.set_device(c, ("/dev/video" + std::to_string(c)).c_str());
    config.cameras[c].width = 8;
    config.cameras[c].height = 4;
  }
  return config;
}

}  // namespace

TEST_GROUP(V4l2Capture) {
  FakeV4l2 fake;
  void add_three(std::uint64_t phase1 = 3 * kMs, std::uint64_t phase2 = 7 * kMs) {
    fake.add_device(device(0, 0));
    fake.add_device(device(1, phase1));
    fake.add_device(device(2, phase2));
  }
};

TEST(V4l2Capture, NegotiatesTheDeepestGreyFormatSizeAndRate) {
  FakeDeviceSpec spec = device(0, 0);
  spec.formats = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_Y10, V4L2_PIX_FMT_Y12};
  spec.interval = {1, 60};
  fake.add_device(spec);
  V4l2CaptureConfig config = config_for(1);
  config.cameras[0].width = 16;
  config.cameras[0].height = 12;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  LONGS_EQUAL(V4L2_PIX_FMT_Y12, capture.camera(0).format()->fourcc);
  LONGS_EQUAL(16, capture.camera(0).width());
  LONGS_EQUAL(12, capture.camera(0).height());
  LONGS_EQUAL(30, fake.interval(0).denominator);  // S_PARM moved it from 1/60 to 1/30 s
  CHECK_EQUAL(kPeriod / 2, capture.pairing_rules().tolerance_ns);
  CHECK(fake.streaming(0));
  capture.stop();
  LONGS_EQUAL(0, fake.mapped_buffers());
  CHECK_FALSE(fake.streaming(0));
}

TEST(V4l2Capture, StreamingStartsOnlyOnceEveryCameraIsReady) {
  add_three();
  V4l2Capture capture(config_for(3), fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  // Free-running sensors start in step: the three STREAMONs follow every camera's setup.
  const auto& calls = fake.calls();
  std::size_t first_streamon = calls.size();
  std::size_t last_setup = 0;
  int streamons = 0;
  for (std::size_t i = 0; i < calls.size(); ++i) {
    if (calls[i].request == VIDIOC_STREAMON) {
      first_streamon = std::min(first_streamon, i);
      ++streamons;
    } else if (calls[i].request == VIDIOC_QBUF || calls[i].request == VIDIOC_S_FMT) {
      last_setup = i;
    }
  }
  LONGS_EQUAL(3, streamons);
  CHECK(last_setup < first_streamon);
  LONGS_EQUAL(3, static_cast<long>(calls.size() - first_streamon));
}

TEST(V4l2Capture, ARefusedFormatSizeOrRateNamesTheDevice) {
  FakeDeviceSpec spec = device(0, 0);
  spec.formats = {V4L2_PIX_FMT_GREY};
  spec.fixed_size = true;
  fake.add_device(spec);
  V4l2CaptureConfig config = config_for(1);
  config.cameras[0].fourcc = V4L2_PIX_FMT_Y16;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kFormatError), static_cast<int>(capture.start()));
  STRCMP_CONTAINS("/dev/video0: refused format 8x4 Y16", capture.last_error().c_str());

  config.cameras[0].fourcc = V4L2_PIX_FMT_GREY;
  config.cameras[0].width = 10;
  V4l2Capture wrong_size(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kFormatError), static_cast<int>(wrong_size.start()));
  STRCMP_CONTAINS("offers 8x4 GREY", wrong_size.last_error().c_str());

  config.cameras[0].width = 8;
  config.interval_denominator = 25;  // the fake runs at 30 or 60 frames per second only
  V4l2Capture wrong_rate(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kFormatError), static_cast<int>(wrong_rate.start()));
  STRCMP_CONTAINS("/dev/video0: refused frame interval 1/25 s", wrong_rate.last_error().c_str());
  LONGS_EQUAL(0, fake.mapped_buffers());
}

TEST(V4l2Capture, AMissingDeviceFailsStartWithItsPath) {
  add_three();
  V4l2CaptureConfig config = config_for(3);
  config.set_device(2, "/dev/video9");
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kDeviceLost), static_cast<int>(capture.start()));
  STRCMP_CONTAINS("/dev/video9: open", capture.last_error().c_str());
  LONGS_EQUAL(0, fake.mapped_buffers());
}

TEST(V4l2Capture, SingleAndMultiPlanarDevicesDeliverTheSameConvertedImage) {
  FakeDeviceSpec single = device(0, 0);
  single.formats = {V4L2_PIX_FMT_Y10};
  single.row_padding = 4;
  FakeDeviceSpec multi = device(1, 1 * kMs);
  multi.formats = {V4L2_PIX_FMT_Y10};
  multi.multiplanar = true;
  fake.add_device(single);
  fake.add_device(multi);
  // Row 0 of the single-planar device: 20 bytes a line (16 + 4 padding). Pixel (x, 0) = 100 x + 3.
  std::vector<std::uint8_t> padded(20 * 4, 0), packed(16 * 4, 0);
  for (int x = 0; x < 8; ++x) {
    const int v = 100 * x + 3;
    padded[static_cast<std::size_t>(2 * x)] = static_cast<std::uint8_t>(v & 0xff);
    padded[static_cast<std::size_t>(2 * x + 1)] = static_cast<std::uint8_t>(v >> 8);
    packed[static_cast<std::size_t>(2 * x)] = static_cast<std::uint8_t>(v & 0xff);
    packed[static_cast<std::size_t>(2 * x + 1)] = static_cast<std::uint8_t>(v >> 8);
  }
  padded[20] = 0x77;  // pixel (0, 1)
  packed[16] = 0x77;
  fake.set_frame_bytes(0, padded);
  fake.set_frame_bytes(1, packed);
  V4l2Capture capture(config_for(2), fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  CHECK_FALSE(capture.camera(0).multiplanar());
  CHECK(capture.camera(1).multiplanar());
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
  LONGS_EQUAL(2, set->present_count());
  for (int c = 0; c < 2; ++c) {
    const CameraFrame& f = set->cameras[c];
    LONGS_EQUAL(1023, f.image.max_value);
    for (int x = 0; x < 8; ++x) LONGS_EQUAL(100 * x + 3, f.image.at(x, 0));
    LONGS_EQUAL(0x77, f.image.at(0, 1));
    LONGS_EQUAL(0, f.image.at(1, 1));
  }
  capture.release(set);
}

TEST(V4l2Capture, PairsThreeCamerasAndReportsTheSkew) {
  add_three(3 * kMs, 7 * kMs);
  V4l2Capture capture(config_for(3), fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  std::uint64_t previous = 0;
  for (int i = 0; i < 10; ++i) {
    const FrameSet* set = nullptr;
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
    LONGS_EQUAL(3, set->present_count());
    LONGS_EQUAL(i, static_cast<long>(set->frame_index));
    CHECK_EQUAL(7 * kMs, static_cast<std::uint64_t>(set->skew_ns));
    CHECK_EQUAL(set->cameras[0].timestamp_ns, set->timestamp_ns);
    CHECK_EQUAL(set->cameras[0].timestamp_ns + 3 * kMs, set->cameras[1].timestamp_ns);
    // V4L2 timestamps have microsecond resolution.
    if (i > 0) CHECK(set->timestamp_ns - previous + 1000 >= kPeriod && set->timestamp_ns - previous <= kPeriod + 1000);
    for (int c = 0; c < 3; ++c) {
      LONGS_EQUAL(set->cameras[0].sequence, set->cameras[c].sequence);
      LONGS_EQUAL(0, set->cameras[c].dropped_before);
    }
    previous = set->timestamp_ns;
    capture.release(set);
  }
  const auto stats = capture.stats();
  LONGS_EQUAL(10, stats.sets_delivered);
  LONGS_EQUAL(0, stats.incomplete_sets);
  LONGS_EQUAL(0, stats.frames_dropped);
}

TEST(V4l2Capture, CamerasOutOfToleranceAreUnpaired) {
  // Camera 2 runs 20 ms after the others: beyond a 5 ms tolerance, each of its frames is alone.
  add_three(1 * kMs, 20 * kMs);
  V4l2CaptureConfig config = config_for(3);
  config.tolerance_ns = 5 * kMs;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  for (int i = 0; i < 5; ++i) {
    const FrameSet* set = nullptr;
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
    LONGS_EQUAL(2, set->present_count());
    CHECK_FALSE(set->cameras[2].present);
    CHECK_EQUAL(1 * kMs, static_cast<std::uint64_t>(set->skew_ns));
    capture.release(set);
  }
  CHECK(capture.stats().unpaired_frames >= 4);
  LONGS_EQUAL(5, capture.stats().incomplete_sets);
}

TEST(V4l2Capture, SequenceGapsAreCountedAsDrops) {
  add_three();
  fake.drop_sequence(1, 3);
  fake.drop_sequence(1, 4);
  V4l2Capture capture(config_for(3), fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  int incomplete = 0;
  for (int i = 0; i < 8; ++i) {
    const FrameSet* set = nullptr;
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
    const std::uint32_t seq = set->cameras[0].sequence;
    if (seq == 3 || seq == 4) {
      CHECK_FALSE(set->cameras[1].present);
      ++incomplete;
    } else {
      CHECK(set->cameras[1].present);
      LONGS_EQUAL(seq == 5 ? 2 : 0, set->cameras[1].dropped_before);
    }
    capture.release(set);
  }
  LONGS_EQUAL(2, incomplete);
  LONGS_EQUAL(2, capture.stats().frames_dropped);
  LONGS_EQUAL(2, capture.stats().incomplete_sets);
}

TEST(V4l2Capture, SequenceModePairsOnTheCounter) {
  add_three(1 * kMs, 2 * kMs);
  fake.drop_sequence(2, 2);
  V4l2CaptureConfig config = config_for(3);
  config.pairing = PairingMode::kSequence;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  for (int i = 0; i < 5; ++i) {
    const FrameSet* set = nullptr;
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
    LONGS_EQUAL(static_cast<long>(i), set->cameras[0].sequence);
    LONGS_EQUAL(static_cast<long>(i), set->cameras[1].sequence);
    CHECK_EQUAL(i != 2, set->cameras[2].present);
    capture.release(set);
  }
}

TEST(V4l2Capture, EndOfFrameStampsAreMovedToTheStartOfExposure) {
  FakeDeviceSpec soe = device(0, 0);
  FakeDeviceSpec eof = device(1, 0);
  eof.timestamp_flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_EOF;
  eof.timestamp_offset_ns = 12 * kMs;  // this sensor stamps 12 ms after the exposure began
  fake.add_device(soe);
  fake.add_device(eof);
  V4l2CaptureConfig config = config_for(2);
  config.eof_to_start_of_exposure_ns = 12 * kMs;
  config.tolerance_ns = 2 * kMs;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
  LONGS_EQUAL(2, set->present_count());
  CHECK_EQUAL(set->cameras[0].timestamp_ns, set->cameras[1].timestamp_ns);
  LONGS_EQUAL(0, set->skew_ns);
  capture.release(set);
}

TEST(V4l2Capture, TimestampsOfAnotherClockAreRefused) {
  add_three();
  fake.set_timestamp_flags(1, V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN);
  V4l2Capture capture(config_for(3), fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kUnsupported), static_cast<int>(capture.acquire(&set, 200)));
  STRCMP_CONTAINS("/dev/video1: buffer timestamps are not CLOCK_MONOTONIC",
                  capture.last_error().c_str());
  CHECK_FALSE(capture.streaming(1));
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
  LONGS_EQUAL(2, set->present_count());
  capture.release(set);
}

TEST(V4l2Capture, AnUnpluggedCameraIsReportedTheOthersGoOnAndItIsReopened) {
  add_three();
  V4l2CaptureConfig config = config_for(3);
  config.reopen_interval_ms = 100;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
  capture.release(set);

  fake.disconnect(1);
  LONGS_EQUAL(static_cast<int>(Status::kDeviceLost), static_cast<int>(capture.acquire(&set, 200)));
  STRCMP_CONTAINS("/dev/video1", capture.last_error().c_str());
  CHECK_FALSE(capture.streaming(1));
  for (int i = 0; i < 3; ++i) {
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
    LONGS_EQUAL(2, set->present_count());
    CHECK_FALSE(set->cameras[1].present);
    capture.release(set);
  }
  fake.reconnect(1);
  bool back = false;  // tried again every 100 ms: within about 4 frames
  for (int i = 0; i < 8 && !back; ++i) {
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
    back = set->cameras[1].present;
    capture.release(set);
  }
  CHECK(back);
  LONGS_EQUAL(2, fake.open_count(1));
  LONGS_EQUAL(1, static_cast<long>(capture.stats().errors));
}

TEST(V4l2Capture, AnIoErrorIsReportedAndTheCameraReopened) {
  add_three();
  V4l2CaptureConfig config = config_for(3);
  config.reopen_interval_ms = 50;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  fake.fail_next_dqbuf(2, EIO);
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kIoError), static_cast<int>(capture.acquire(&set, 200)));
  STRCMP_CONTAINS("/dev/video2: VIDIOC_DQBUF: Input/output error", capture.last_error().c_str());
  int full = 0;
  for (int i = 0; i < 8; ++i) {
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
    full += set->present_count() == 3 ? 1 : 0;
    capture.release(set);
  }
  CHECK(full >= 5);
  LONGS_EQUAL(2, fake.open_count(2));
}

TEST(V4l2Capture, ACorruptFrameIsADrop) {
  add_three();
  V4l2Capture capture(config_for(3), fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  fake.flag_next_frame_error(0);
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
  CHECK_FALSE(set->cameras[0].present);
  capture.release(set);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
  CHECK(set->cameras[0].present);
  LONGS_EQUAL(1, set->cameras[0].dropped_before);
  capture.release(set);
}

TEST(V4l2Capture, ASilentCameraTimesOutAndResumes) {
  add_three();
  V4l2CaptureConfig config = config_for(3);
  config.camera_timeout_ms = 300;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  fake.stall(0, true);
  const FrameSet* set = nullptr;
  Status status = Status::kOk;
  int sets = 0;
  for (int i = 0; i < 20 && status == Status::kOk; ++i) {
    status = capture.acquire(&set, 1000);
    if (status == Status::kOk) {
      CHECK_FALSE(set->cameras[0].present);
      ++sets;
      capture.release(set);
    }
  }
  LONGS_EQUAL(static_cast<int>(Status::kTimeout), static_cast<int>(status));
  STRCMP_CONTAINS("/dev/video0: no frame for 300 ms", capture.last_error().c_str());
  CHECK(sets >= 4);  // the other two kept delivering, waiting for camera 0 each time
  fake.stall(0, false);
  bool back = false;
  for (int i = 0; i < 4 && !back; ++i) {
    LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
    back = set->cameras[0].present;
    capture.release(set);
  }
  CHECK(back);
}

TEST(V4l2Capture, NothingArrivingIsATimeout) {
  add_three();
  V4l2Capture capture(config_for(3), fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  for (int c = 0; c < 3; ++c) fake.stall(c, true);
  const FrameSet* set = nullptr;
  const std::uint64_t before = fake.now();
  LONGS_EQUAL(static_cast<int>(Status::kTimeout), static_cast<int>(capture.acquire(&set, 50)));
  POINTERS_EQUAL(nullptr, set);
  CHECK(fake.now() - before >= 50 * kMs);
  STRCMP_CONTAINS("no frame set within 50 ms", capture.last_error().c_str());
}

TEST(V4l2Capture, AConsumerHoldingEverySlotLosesFramesNotSets) {
  add_three();
  V4l2Capture capture(config_for(3), fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  const FrameSet* held[moccd::capacity::kFramePoolSlots] = {};
  for (auto& h : held) LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&h, 200)));
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kTimeout), static_cast<int>(capture.acquire(&set, 100)));
  CHECK(capture.stats().frames_dropped >= 6);
  for (auto& h : held) capture.release(h);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.acquire(&set, 200)));
  CHECK(set->cameras[0].dropped_before >= 2);
  capture.release(set);
}

TEST(V4l2Capture, NoHeapAfterStartThroughDropsFaultsAndReopen) {
  FakeDeviceSpec multi = device(2, 7 * kMs);
  multi.multiplanar = true;
  multi.formats = {V4L2_PIX_FMT_Y10P};
  fake.add_device(device(0, 0));
  fake.add_device(device(1, 3 * kMs));
  fake.add_device(multi);
  fake.drop_sequence(0, 5);
  V4l2CaptureConfig config = config_for(3);
  config.reopen_interval_ms = 50;
  V4l2Capture capture(config, fake);
  LONGS_EQUAL(static_cast<int>(Status::kOk), static_cast<int>(capture.start()));
  HeapCounter heap;
  int delivered = 0;
  for (int i = 0; i < 40; ++i) {
    if (i == 10) fake.disconnect(1);
    if (i == 15) fake.reconnect(1);
    if (i == 20) fake.fail_next_dqbuf(2, EIO);
    const FrameSet* set = nullptr;
    if (capture.acquire(&set, 200) == Status::kOk) {
      ++delivered;
      capture.release(set);
    }
  }
  LONGS_EQUAL(0, heap.allocations());
  CHECK(delivered >= 35);
  LONGS_EQUAL(2, fake.open_count(1));
  LONGS_EQUAL(2, fake.open_count(2));
}
