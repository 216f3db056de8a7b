// The measured outcome of each fault case, collected while the tests run. With the environment
// variable MOCCD_RELIABILITY_TABLE=FILE the rows are written to FILE as a Markdown table when the
// process ends (scripts/reliability-table.sh puts it into docs/reliability.md). Fixed storage, so
// that recording a row inside a test allocates nothing the leak check would see.
#pragma once

namespace moccd {
namespace test {

struct FaultOutcome {
  int order = 0;                  // row of the table (0 .. 31)
  const char* name = "";
  const char* fault = "";         // what the file HAL injects, in words
  const char* expected = "";      // what the tracker must do
  int window_first = 0;
  int window_last = 0;            // -1: to the end
  int reaction = -1;              // frames from the fault's start to the first non-tracking frame
  int valid_in_window = 0;        // frames of the window with a valid pose
  int window_frames = 0;
  int recovery = -1;              // frames from the fault's end to tracking again; -1 never
  double max_valid_error = 0;     // largest point error of any frame reported valid (m)
  int wrong_valid = 0;            // frames reported valid with an error above the bound
};

void record_outcome(const FaultOutcome& outcome);

}  // namespace test
}  // namespace moccd
