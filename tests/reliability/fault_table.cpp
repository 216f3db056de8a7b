#include "fault_table.hpp"

#include <cstdio>
#include <cstdlib>

namespace moccd {
namespace test {
namespace {

constexpr int kMaxRows = 32;

struct Table {
  FaultOutcome rows[kMaxRows];
  bool filled[kMaxRows] = {};

  ~Table() {
    const char* path = std::getenv("MOCCD_RELIABILITY_TABLE");
    if (path == nullptr) return;
    std::FILE* f = std::fopen(path, "w");
    if (f == nullptr) {
      std::perror(path);
      return;
    }
    std::fprintf(f,
                 "| case | fault (frames) | expected | reaction (frames) | valid poses in fault | "
                 "recovery (frames) | largest error of a valid pose | valid poses off by > 5 cm |\n"
                 "|---|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < kMaxRows; ++i) {
      if (!filled[i]) continue;
      const FaultOutcome& o = rows[i];
      char window[32], reaction[16], recovery[24];
      if (o.window_last < 0) std::snprintf(window, sizeof window, "%d..end", o.window_first);
      else std::snprintf(window, sizeof window, "%d..%d", o.window_first, o.window_last);
      if (o.reaction < 0) std::snprintf(reaction, sizeof reaction, "none");
      else std::snprintf(reaction, sizeof reaction, "%d", o.reaction);
      if (o.window_last < 0) std::snprintf(recovery, sizeof recovery, "(no recovery)");
      else if (o.recovery < 0) std::snprintf(recovery, sizeof recovery, "never");
      else std::snprintf(recovery, sizeof recovery, "%d", o.recovery);
      std::fprintf(f, "| %s | %s (%s) | %s | %s | %d of %d | %s | %.1f mm | %d |\n", o.name, o.fault,
                   window, o.expected, reaction, o.valid_in_window, o.window_frames, recovery,
                   o.max_valid_error * 1000, o.wrong_valid);
    }
    std::fclose(f);
  }
};

Table table;

}  // namespace

void record_outcome(const FaultOutcome& outcome) {
  if (outcome.order < 0 || outcome.order >= kMaxRows) return;
  table.rows[outcome.order] = outcome;
  table.filled[outcome.order] = true;
}

}  // namespace test
}  // namespace moccd
