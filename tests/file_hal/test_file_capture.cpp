#include <time.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "file/file_capture.hpp"
#include "heap_counter.hpp"
#include "sequence_fixture.hpp"

#include <CppUTest/TestHarness.h>

using moccd::Status;
using moccd::hal::CameraFrame;
using moccd::hal::FaultEvent;
using moccd::hal::FaultKind;
using moccd::hal::FileCapture;
using moccd::hal::FileCaptureConfig;
using moccd::hal::FrameSet;
using moccd::hal::PlaybackMode;
using moccd::test::recorded_time;
using moccd::test::SmallSequence;
using moccd::test::TempDir;
using moccd::test::test_sample;
using moccd::test::write_small_sequence;

namespace {

std::uint64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ULL + ts.tv_nsec;
}

bool image_is(const CameraFrame& frame, int f, int c, int maxval) {
  for (int y = 0; y < frame.image.height; ++y)
    for (int x = 0; x < frame.image.width; ++x)
      if (frame.image.at(x, y) != test_sample(f, c, x, y, maxval)) return false;
  return true;
}

std::int64_t nominal(int frame, double fps) { return std::llround(frame * 1e9 / fps); }

// yaml-cpp builds its scanner's tables on first use and keeps them: done once before any test
// runs (a good and a malformed file), so CppUTest's leak detector does not report them.
const bool kYamlWarmedUp = [] {
  TempDir dir;
  write_small_sequence(dir.path(), SmallSequence{});
  moccd::SequenceInfo info;
  moccd::Rig rig;
  std::string error;
  bool loaded = moccd::ok(moccd::load_sequence(dir.path(), info, rig, error));
  moccd::test::write_text(dir.file("sequence.yaml"), "version: 1\nname: [x\n");
  loaded = loaded && !moccd::ok(moccd::load_sequence(dir.path(), info, rig, error));
  return loaded;
}();

}  // namespace

TEST_GROUP(FileCapture) {
  TempDir dir;
  SmallSequence small;
  FileCaptureConfig config;

  void setup() override {
    CHECK_TRUE(kYamlWarmedUp);
    config.sequence_dir = dir.path();
  }

  const FrameSet* next(FileCapture& capture) {
    const FrameSet* set = nullptr;
    const Status s = capture.acquire(&set, 1000);
    if (s != Status::kOk) FAIL(capture.last_error().c_str());
    return set;
  }

  bool error_mentions(const FileCapture& capture, const char* words) {
    return std::strstr(capture.last_error().c_str(), words) != nullptr;
  }
};

TEST(FileCapture, Replays8BitExactlyWithNominalTimestamps) {
  write_small_sequence(dir.path(), small);
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.init_status()));
  LONGS_EQUAL(3, capture.camera_count());
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  for (int f = 0; f < small.frames; ++f) {
    const FrameSet* set = next(capture);
    LONGS_EQUAL(f, set->frame_index);
    LONGS_EQUAL(3, set->present_count());
    for (int c = 0; c < 3; ++c) {
      CHECK_TRUE(image_is(set->cameras[c], f, c, 255));
      LONGS_EQUAL(255, set->cameras[c].image.max_value);
      CHECK_EQUAL(static_cast<std::uint64_t>(nominal(f, small.fps)), set->cameras[c].timestamp_ns);
      LONGS_EQUAL(0, set->cameras[c].dropped_before);
    }
    LONGS_EQUAL(0, set->skew_ns);
    capture.release(set);
  }
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kEndOfStream), static_cast<int>(capture.acquire(&set, 10)));
  POINTERS_EQUAL(nullptr, set);
  LONGS_EQUAL(small.frames, capture.stats().sets_delivered);
  LONGS_EQUAL(0, capture.stats().incomplete_sets);
}

TEST(FileCapture, Replays16BitWithRecordedTimestamps) {
  small.maxval = 4095;
  small.timestamps = true;
  write_small_sequence(dir.path(), small);
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  for (int f = 0; f < small.frames; ++f) {
    const FrameSet* set = next(capture);
    for (int c = 0; c < 3; ++c) {
      CHECK_TRUE(image_is(set->cameras[c], f, c, 4095));
      LONGS_EQUAL(4095, set->cameras[c].image.max_value);
      CHECK_EQUAL(static_cast<std::uint64_t>(recorded_time(f, c)), set->cameras[c].timestamp_ns);
    }
    CHECK_EQUAL(static_cast<std::uint64_t>(recorded_time(f, 0)), set->timestamp_ns);
    LONGS_EQUAL(recorded_time(f, 2) - recorded_time(f, 0), set->skew_ns);
    capture.release(set);
  }
}

TEST(FileCapture, TrailingSlashInTheSequencePath) {
  write_small_sequence(dir.path(), small);
  config.sequence_dir = dir.path() + "/";
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  const FrameSet* set = next(capture);
  CHECK_TRUE(image_is(set->cameras[1], 0, 1, 255));
  STRCMP_EQUAL("small", capture.sequence().name.c_str());
  capture.release(set);
}

TEST(FileCapture, NoHeapAfterStartOverAWholeReplayWithErrorsAndFaults) {
  small.frames = 12;
  small.timestamps = true;
  write_small_sequence(dir.path(), small);
  ::unlink(dir.file("cam1/000004.pgm").c_str());
  moccd::test::write_text(dir.file("cam2/000006.pgm"), "P5\n8 6\n255\n");
  config.faults.add(FaultEvent{FaultKind::kDrop, 0, 2, 3, 1.0, 0});
  config.faults.add(FaultEvent{FaultKind::kNoise, 2, 8, 9, 1.0, 0});
  config.faults.add(FaultEvent{FaultKind::kFreeze, 1, 9, 10, 1.0, 0});
  config.faults.add(FaultEvent{FaultKind::kTimestampOffset, 0, 0, -1, 0.5, -90000000});
  config.loop = true;
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  int delivered = 0;
  std::uint64_t checksum = 0;
  {
    moccd::test::HeapCounter heap;
    for (int i = 0; i < 2 * small.frames; ++i) {
      const FrameSet* set = nullptr;
      if (capture.acquire(&set, 100) != Status::kOk) break;
      for (int c = 0; c < 3; ++c)
        if (set->cameras[c].present) checksum += set->cameras[c].image.at(3, 2);
      ++delivered;
      capture.release(set);
    }
    LONGS_EQUAL(0, heap.allocations());
  }
  LONGS_EQUAL(2 * small.frames, delivered);
  CHECK_TRUE(checksum > 0);
  LONGS_EQUAL(4, capture.stats().errors);  // two broken files, each in both loops
}

TEST(FileCapture, DisabledCameraIsNeverPresent) {
  write_small_sequence(dir.path(), small);
  ::unlink(dir.file("cam1/000000.pgm").c_str());  // never read, so never an error
  config.camera_mask = 0x5;
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  const FrameSet* set = next(capture);
  CHECK_TRUE(set->cameras[0].present);
  CHECK_FALSE(set->cameras[1].present);
  CHECK_TRUE(set->cameras[2].present);
  LONGS_EQUAL(0, capture.stats().errors);
  LONGS_EQUAL(0, capture.stats().incomplete_sets);
  capture.release(set);
}

TEST(FileCapture, MissingFrameIsAGapNamingTheFile) {
  write_small_sequence(dir.path(), small);
  ::unlink(dir.file("cam2/000001.pgm").c_str());
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  capture.release(next(capture));
  const FrameSet* set = next(capture);
  CHECK_TRUE(set->cameras[0].present);
  CHECK_TRUE(set->cameras[1].present);
  CHECK_FALSE(set->cameras[2].present);
  CHECK_TRUE(error_mentions(capture, "cam2/000001.pgm"));
  LONGS_EQUAL(1, capture.stats().incomplete_sets);
  capture.release(set);
  set = next(capture);
  CHECK_TRUE(set->cameras[2].present);
  LONGS_EQUAL(1, set->cameras[2].dropped_before);
  CHECK_TRUE(image_is(set->cameras[2], 2, 2, 255));
  capture.release(set);
}

TEST(FileCapture, BrokenImagesAreGapsNamingTheFile) {
  write_small_sequence(dir.path(), small);
  ::truncate(dir.file("cam0/000001.pgm").c_str(), 30);
  moccd::test::write_test_pgm(dir.file("cam1/000002.pgm"), 2, 1, 9, 6, 255);
  moccd::test::write_text(dir.file("cam2/000003.pgm"), "P6\n8 6\n255\n");
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  capture.release(next(capture));
  const struct { int camera; const char* file; const char* what; } cases[] = {
      {0, "cam0/000001.pgm", "truncated"},
      {1, "cam1/000002.pgm", "resolution is 8x6"},
      {2, "cam2/000003.pgm", "P5"}};
  for (const auto& k : cases) {
    const FrameSet* set = next(capture);
    CHECK_FALSE(set->cameras[k.camera].present);
    LONGS_EQUAL(2, set->present_count());
    CHECK_TRUE(error_mentions(capture, k.file));
    CHECK_TRUE(error_mentions(capture, k.what));
    capture.release(set);
  }
  LONGS_EQUAL(3, capture.stats().errors);
}

TEST(FileCapture, MissingCameraFolderFailsStart) {
  write_small_sequence(dir.path(), small);
  std::system(("rm -rf " + dir.file("cam2")).c_str());
  FileCapture capture(config);
  LONGS_EQUAL(static_cast<int>(Status::kMissing), static_cast<int>(capture.start()));
  CHECK_TRUE(error_mentions(capture, "cam2"));
  CHECK_TRUE(error_mentions(capture, "camera folder missing"));
}

TEST(FileCapture, MalformedSequenceYamlFailsWithFileAndKey) {
  write_small_sequence(dir.path(), small);
  moccd::test::write_text(dir.file("sequence.yaml"),
                          "version: 1\nname: x\nframes: 5\nfps: 25\nforearm_length: 0.27\n"
                          "hand_length: 0.19\ninit: [1, 2, 3]\n");
  FileCapture capture(config);
  LONGS_EQUAL(static_cast<int>(Status::kFormatError), static_cast<int>(capture.init_status()));
  LONGS_EQUAL(static_cast<int>(Status::kFormatError), static_cast<int>(capture.start()));
  CHECK_TRUE(error_mentions(capture, "sequence.yaml:7"));
  CHECK_TRUE(error_mentions(capture, "'init'"));
  LONGS_EQUAL(0, capture.camera_count());
}

TEST(FileCapture, MissingSequenceFolder) {
  config.sequence_dir = dir.file("nothing");
  FileCapture capture(config);
  LONGS_EQUAL(static_cast<int>(Status::kMissing), static_cast<int>(capture.init_status()));
  CHECK_TRUE(error_mentions(capture, "nothing/sequence.yaml"));
}

TEST(FileCapture, MalformedTimestampsFailStart) {
  small.timestamps = true;
  write_small_sequence(dir.path(), small);
  moccd::test::write_text(dir.file("timestamps.csv"), "frame,camera,t_ns\n0,0,100\n0,7,200\n");
  FileCapture capture(config);
  LONGS_EQUAL(static_cast<int>(Status::kFormatError), static_cast<int>(capture.start()));
  CHECK_TRUE(error_mentions(capture, "timestamps.csv:3"));
}

TEST(FileCapture, IncompleteTimestampsMakeAGap) {
  small.timestamps = true;
  write_small_sequence(dir.path(), small);
  moccd::test::write_text(dir.file("timestamps.csv"),
                          "frame,camera,t_ns\n0,0,100\n0,1,200\n0,2,300\n1,0,400\n1,2,500\n");
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  const FrameSet* set = next(capture);
  LONGS_EQUAL(3, set->present_count());
  LONGS_EQUAL(200, set->skew_ns);
  capture.release(set);
  set = next(capture);
  CHECK_FALSE(set->cameras[1].present);
  CHECK_TRUE(error_mentions(capture, "no entry for frame 1 camera 1"));
  capture.release(set);
}

TEST(FileCapture, DropsFromAListAndTheirCounts) {
  write_small_sequence(dir.path(), small);
  config.faults.add(FaultEvent{FaultKind::kDrop, 1, 1, 2, 1.0, 0});
  config.faults.add(FaultEvent{FaultKind::kDrop, -1, 4, 4, 1.0, 0});
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  const bool expect_present[5][3] = {
      {true, true, true}, {true, false, true}, {true, false, true}, {true, true, true},
      {false, false, false}};
  for (int f = 0; f < 5; ++f) {
    const FrameSet* set = next(capture);
    for (int c = 0; c < 3; ++c) CHECK_EQUAL(expect_present[f][c], set->cameras[c].present);
    if (f == 3) LONGS_EQUAL(2, set->cameras[1].dropped_before);
    capture.release(set);
  }
  LONGS_EQUAL(5, capture.stats().frames_dropped);
  LONGS_EQUAL(3, capture.stats().incomplete_sets);
}

TEST(FileCapture, LoopWithPassesEndsAfterTheLastPass) {
  small.frames = 4;
  write_small_sequence(dir.path(), small);
  config.loop = true;
  config.passes = 3;
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  std::uint64_t previous_time = 0;
  for (int i = 0; i < 3 * small.frames; ++i) {
    const FrameSet* set = next(capture);
    LONGS_EQUAL(i % small.frames, static_cast<long>(set->frame_index));
    // Time runs on across passes: each pass is one sequence period later.
    if (i > 0) CHECK_TRUE(set->timestamp_ns > previous_time);
    previous_time = set->timestamp_ns;
    capture.release(set);
  }
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kEndOfStream), static_cast<int>(capture.acquire(&set, 100)));
  CHECK_TRUE(set == nullptr);
  LONGS_EQUAL(3 * small.frames, static_cast<long>(capture.stats().sets_delivered));
}

TEST(FileCapture, RandomDropsAreSeededAndNearTheirProbability) {
  small.frames = 4;
  write_small_sequence(dir.path(), small);
  config.loop = true;
  auto pattern = [&](std::uint64_t seed) {
    FileCaptureConfig c = config;
    c.faults.seed = seed;
    c.faults.add(FaultEvent{FaultKind::kDrop, -1, 0, -1, 0.25, 0});
    FileCapture capture(c);
    capture.start();
    std::string bits;
    for (int i = 0; i < 400; ++i) {
      const FrameSet* set = nullptr;
      capture.acquire(&set, 100);
      for (int k = 0; k < 3; ++k) bits += set->cameras[k].present ? '1' : '0';
      capture.release(set);
    }
    return bits;
  };
  const std::string a = pattern(7), b = pattern(7), other = pattern(8);
  CHECK_TRUE(a == b);
  CHECK_FALSE(a == other);
  long dropped = 0;
  for (char ch : a) dropped += ch == '0' ? 1 : 0;
  // 1200 draws at p = 0.25: mean 300, standard deviation 15.
  CHECK_TRUE(dropped > 240 && dropped < 360);
}

TEST(FileCapture, CameraMissingForARangeAndForever) {
  small.frames = 6;
  write_small_sequence(dir.path(), small);
  config.faults.add(FaultEvent{FaultKind::kMissing, 0, 1, 2, 1.0, 0});
  config.faults.add(FaultEvent{FaultKind::kMissing, 2, 3, -1, 1.0, 0});
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  for (int f = 0; f < 6; ++f) {
    const FrameSet* set = next(capture);
    CHECK_EQUAL(!(f == 1 || f == 2), set->cameras[0].present);
    CHECK_TRUE(set->cameras[1].present);
    CHECK_EQUAL(f < 3, set->cameras[2].present);
    capture.release(set);
  }
  LONGS_EQUAL(0, capture.stats().frames_dropped);
}

TEST(FileCapture, CorruptImages) {
  write_small_sequence(dir.path(), small);
  config.faults.add(FaultEvent{FaultKind::kBlack, 0, 0, 0, 1.0, 0});
  config.faults.add(FaultEvent{FaultKind::kSaturated, 1, 0, 0, 1.0, 0});
  config.faults.add(FaultEvent{FaultKind::kNoise, 2, 0, 0, 1.0, 0});
  config.faults.add(FaultEvent{FaultKind::kStripes, 0, 1, 1, 1.0, 0});
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  const FrameSet* set = next(capture);
  int differing = 0;
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 8; ++x) {
      LONGS_EQUAL(0, set->cameras[0].image.at(x, y));
      LONGS_EQUAL(255, set->cameras[1].image.at(x, y));
      differing += set->cameras[2].image.at(x, y) != test_sample(0, 2, x, y, 255) ? 1 : 0;
    }
  }
  CHECK_TRUE(differing > 40);  // noise replaced nearly every one of the 48 samples
  capture.release(set);
  // 16-row stripes on a 6-row image: rows 0..5 are in the first (untouched) band.
  set = next(capture);
  CHECK_TRUE(image_is(set->cameras[0], 1, 0, 255));
  capture.release(set);
}

TEST(FileCapture, StripesSaturateEveryOtherBand) {
  small.height = 40;
  small.frames = 1;
  write_small_sequence(dir.path(), small);
  config.faults.add(FaultEvent{FaultKind::kStripes, 1, 0, 0, 1.0, 0});
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  const FrameSet* set = next(capture);
  for (int y = 0; y < 40; ++y) {
    const bool band = (y / 16) % 2 == 1;
    for (int x = 0; x < 8; ++x)
      LONGS_EQUAL(band ? 255 : test_sample(0, 1, x, y, 255), set->cameras[1].image.at(x, y));
  }
  capture.release(set);
}

TEST(FileCapture, FrozenCameraRepeatsOneImageWhileTimeRunsOn) {
  write_small_sequence(dir.path(), small);
  config.faults.add(FaultEvent{FaultKind::kFreeze, 1, 2, -1, 1.0, 0});
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  for (int f = 0; f < 5; ++f) {
    const FrameSet* set = next(capture);
    CHECK_TRUE(image_is(set->cameras[1], f < 2 ? f : 2, 1, 255));
    CHECK_TRUE(image_is(set->cameras[0], f, 0, 255));
    CHECK_EQUAL(static_cast<std::uint64_t>(nominal(f, small.fps)), set->cameras[1].timestamp_ns);
    capture.release(set);
  }
}

TEST(FileCapture, TimestampSkewAndOutOfOrder) {
  write_small_sequence(dir.path(), small);
  config.faults.add(FaultEvent{FaultKind::kTimestampOffset, 2, 0, -1, 1.0, 3000000});
  config.faults.add(FaultEvent{FaultKind::kTimestampOffset, 0, 3, 3, 1.0, -100000000});
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  std::uint64_t previous0 = 0;
  for (int f = 0; f < 5; ++f) {
    const FrameSet* set = next(capture);
    CHECK_EQUAL(static_cast<std::uint64_t>(nominal(f, small.fps) + 3000000),
                set->cameras[2].timestamp_ns);
    if (f != 3) LONGS_EQUAL(3000000, set->skew_ns);
    if (f == 3) CHECK_TRUE(set->cameras[0].timestamp_ns < previous0);  // out of order
    previous0 = set->cameras[0].timestamp_ns;
    capture.release(set);
  }
}

TEST(FileCapture, DelayedSetTimesOutThenArrives) {
  write_small_sequence(dir.path(), small);
  config.faults.add(FaultEvent{FaultKind::kDelay, -1, 1, 1, 1.0, 60000});
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  capture.release(next(capture));
  const std::uint64_t t0 = now_ns();
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kTimeout), static_cast<int>(capture.acquire(&set, 10)));
  POINTERS_EQUAL(nullptr, set);
  LONGS_EQUAL(0, static_cast<int>(capture.acquire(&set, 1000)));
  const std::uint64_t elapsed = now_ns() - t0;
  LONGS_EQUAL(1, set->frame_index);
  CHECK_TRUE(elapsed >= 60000000ULL);
  CHECK_TRUE(elapsed < 500000000ULL);
  capture.release(set);
}

TEST(FileCapture, RecordedRatePacesByTimestamps) {
  small.fps = 50;
  write_small_sequence(dir.path(), small);
  config.playback = PlaybackMode::kRecordedRate;
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  const std::uint64_t t0 = now_ns();
  for (int f = 0; f < 5; ++f) capture.release(next(capture));
  const std::uint64_t elapsed = now_ns() - t0;
  CHECK_TRUE(elapsed >= 80000000ULL);  // frames 0..4 at 20 ms spacing
  CHECK_TRUE(elapsed < 400000000ULL);
}

TEST(FileCapture, LoopRestartsWithIncreasingTimestamps) {
  small.frames = 3;
  write_small_sequence(dir.path(), small);
  config.loop = true;
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  std::uint64_t previous = 0;
  for (int i = 0; i < 9; ++i) {
    const FrameSet* set = next(capture);
    LONGS_EQUAL(i % 3, set->frame_index);
    LONGS_EQUAL(i, set->cameras[0].sequence);
    CHECK_TRUE(image_is(set->cameras[0], i % 3, 0, 255));
    if (i > 0) CHECK_EQUAL(previous + 40000000ULL, set->timestamp_ns);
    previous = set->timestamp_ns;
    capture.release(set);
  }
}

TEST(FileCapture, PoolExhaustionIsReportedNotFatal) {
  small.frames = 8;
  write_small_sequence(dir.path(), small);
  FileCapture capture(config);
  LONGS_EQUAL(0, static_cast<int>(capture.start()));
  const FrameSet* held[moccd::capacity::kFramePoolSlots];
  for (auto& h : held) h = next(capture);
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(capture.acquire(&set, 10)));
  CHECK_TRUE(error_mentions(capture, "borrowed"));
  capture.release(held[0]);
  set = next(capture);
  LONGS_EQUAL(moccd::capacity::kFramePoolSlots, set->frame_index);  // no frame was skipped
  CHECK_TRUE(image_is(set->cameras[0], moccd::capacity::kFramePoolSlots, 0, 255));
  capture.release(set);
  for (int i = 1; i < moccd::capacity::kFramePoolSlots; ++i) capture.release(held[i]);
}

TEST(FileCapture, AcquireBeforeStartIsAnError) {
  write_small_sequence(dir.path(), small);
  FileCapture capture(config);
  const FrameSet* set = nullptr;
  LONGS_EQUAL(static_cast<int>(Status::kInvalidArgument), static_cast<int>(capture.acquire(&set, 10)));
}

// The tolerance a replay's camera screen follows: half the frame interval of sequence.yaml's fps,
// as the recording rig's timestamp pairing would have had by default; 0 without a sequence.
TEST(FileCapture, ThePairingToleranceIsHalfTheSequencesFrameInterval) {
  const struct {
    double fps;
    std::uint64_t tolerance_ns;
  } rates[] = {{5, 100000000}, {15, 33333333}, {30, 16666666}};
  for (const auto& rate : rates) {
    small.fps = rate.fps;
    write_small_sequence(dir.path(), small);
    const FileCapture capture(config);
    CHECK_TEXT(ok(capture.init_status()), capture.last_error().c_str());
    UNSIGNED_LONGLONGS_EQUAL(rate.tolerance_ns, capture.pairing_tolerance_ns());
  }
  config.sequence_dir = dir.file("missing");
  const FileCapture none(config);
  UNSIGNED_LONGLONGS_EQUAL(0, none.pairing_tolerance_ns());
}
