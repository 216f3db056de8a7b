// Determinism of the tracker: the same replay gives bit-identical output run to run, and the output
// of the replay matches the committed golden file golden_replay.txt, so that any numeric change of
// the tracker shows up here and is made deliberately (regenerate: scripts/regenerate-golden.sh).
#include <cfenv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "replay_fixture.hpp"

#include <CppUTest/TestHarness.h>


using namespace moccd;
using namespace moccd::test;

namespace {

const char* const kGoldenPath = MOCCD_SOURCE_DIR "/tests/reliability/golden_replay.txt";

// How far a golden phi entry may be from this build's (metres, radians). The host build that wrote
// the file matches it bit for bit; the aarch64 build under qemu differs by up to 1e-8 (measured,
// docs/reliability.md "Determinism"): the fits stop on a step tolerance, so last-bit differences of
// the arithmetic show up at that level. 1e-7 leaves a margin of ten over that and is still far
// below any deliberate change of the tracker (those move phi by 1e-5 and more).
constexpr double kGoldenTolerance = 1e-7;

ReplayRun first_run, second_run;  // 32 records each: kept off the stack

void write_golden(const ReplayRun& run) {
  std::FILE* f = std::fopen(kGoldenPath, "w");
  CHECK_TEXT(f != nullptr, kGoldenPath);
  std::fprintf(f,
               "# Golden output of the tracker (default TrackerConfig) on the reliability replay of\n"
               "# tests/reliability/replay_fixture.hpp: %d frames of the model's silhouettes, no faults.\n"
               "# One line per frame: frame, state (0 tracking, 1 degraded, 2 lost), pose_valid, then\n"
               "# phi (p1x p1y p1z alpha1 beta1 alpha2 beta2 r1 r4) as C99 hexadecimal floats (exact).\n"
               "# Determinism.GoldenReplay compares states exactly and phi within %g.\n"
               "# Regenerate after a deliberate numeric change of the tracker: scripts/regenerate-golden.sh\n"
               "# (runs the test with MOCCD_REGENERATE_GOLDEN=1, which rewrites this file), then review the diff.\n",
               kReplayFrames, kGoldenTolerance);
  for (int i = 0; i < run.frames; ++i) {
    const FrameRecord& r = run.records[i];
    std::fprintf(f, "%d %d %d", static_cast<int>(r.frame_index), static_cast<int>(r.state), r.pose_valid ? 1 : 0);
    for (int k = 0; k < kPhiDim; ++k) std::fprintf(f, " %a", r.phi[k]);
    std::fprintf(f, "\n");
  }
  const int closed = std::fclose(f);
  LONGS_EQUAL(0, closed);
}

}  // namespace

TEST_GROUP(Determinism) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

TEST(Determinism, TheSameReplayGivesBitIdenticalOutput) {
  run_replay(hal::FaultPlan{}, replay_config(), first_run);
  run_replay(hal::FaultPlan{}, replay_config(), second_run);
  CHECK_TRUE(ok(first_run.start));
  LONGS_EQUAL(kReplayFrames, first_run.frames);
  LONGS_EQUAL(first_run.frames, second_run.frames);
  for (int i = 0; i < first_run.frames; ++i) {
    const FrameRecord& a = first_run.records[i];
    const FrameRecord& b = second_run.records[i];
    CHECK_TRUE(a.state == b.state);
    CHECK_EQUAL(a.pose_valid, b.pose_valid);
    // Bit patterns, not values: -0.0 against 0.0 or two NaNs would compare wrongly as doubles.
    CHECK_EQUAL(0, std::memcmp(a.phi.data(), b.phi.data(), sizeof(double) * kPhiDim));
  }
}

TEST(Determinism, GoldenReplay) {
  // The golden file holds the default configuration's output; the light one of sanitizer builds
  // has other numbers (those builds check memory, the optimised ones the numbers).
  if (light_tracker()) return;
  run_replay(hal::FaultPlan{}, TrackerConfig{}, first_run);
  CHECK_TRUE(ok(first_run.start));
  LONGS_EQUAL(kReplayFrames, first_run.frames);
  if (std::getenv("MOCCD_REGENERATE_GOLDEN") != nullptr) {
    write_golden(first_run);
    return;
  }
  std::FILE* f = std::fopen(kGoldenPath, "r");
  CHECK_TEXT(f != nullptr, kGoldenPath);
  char line[1024];
  int frames = 0;
  double worst = 0;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (line[0] == '#' || line[0] == '\n') continue;
    int frame = -1, state = -1, valid = -1, used = 0;
    double phi[kPhiDim];
    char* p = line;
    CHECK_EQUAL(3, std::sscanf(p, "%d %d %d%n", &frame, &state, &valid, &used));
    p += used;
    for (int k = 0; k < kPhiDim; ++k) {
      char* end = nullptr;
      phi[k] = std::strtod(p, &end);
      CHECK_TEXT(end != p, line);
      p = end;
    }
    CHECK_TEXT(frame == frames && frame < first_run.frames, line);
    const FrameRecord& r = first_run.records[frame];
    LONGS_EQUAL_TEXT(state, static_cast<int>(r.state), line);
    LONGS_EQUAL_TEXT(valid, r.pose_valid ? 1 : 0, line);
    for (int k = 0; k < kPhiDim; ++k) {
      const double d = std::fabs(phi[k] - r.phi[k]);
      if (d > worst) worst = d;
      if (!(d <= kGoldenTolerance)) {
        char what[160];
        std::snprintf(what, sizeof what, "frame %d phi[%d]: golden %.17g, now %.17g", frame, k, phi[k], r.phi[k]);
        std::fclose(f);
        FAIL(what);
      }
    }
    ++frames;
  }
  std::fclose(f);
  LONGS_EQUAL_TEXT(first_run.frames, frames, "frames in the golden file");
  if (std::getenv("MOCCD_RELIABILITY_VERBOSE") != nullptr)
    std::fprintf(stderr, "golden replay: largest difference %.3g\n", worst);
}
