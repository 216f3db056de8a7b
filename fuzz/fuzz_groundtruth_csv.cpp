// load_ground_truth on an arbitrary groundtruth.csv: accepted rows have strictly increasing frame
// numbers and finite points.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_checks.hpp"
#include "fuzz_file.hpp"
#include "moccd/io/sequence.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  moccd::fuzz::write_input("groundtruth.csv", data, size);
  std::vector<moccd::GroundTruthRow> rows;
  std::string error;
  if (!moccd::ok(moccd::load_ground_truth(moccd::fuzz::work_dir(), rows, error))) {
    if (error.empty()) moccd::fuzz::broken("a failed read gave no message");
    return 0;
  }
  int previous = -1;
  for (const moccd::GroundTruthRow& row : rows) {
    if (row.frame <= previous) moccd::fuzz::broken("frames not increasing");
    previous = row.frame;
    if (!row.points.p1.allFinite() || !row.points.p2.allFinite() || !row.points.p3.allFinite())
      moccd::fuzz::broken("point not finite");
  }
  return 0;
}
