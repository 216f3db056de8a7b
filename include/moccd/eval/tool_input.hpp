// What the evaluation tools (moccd-eval, moccd-converge) read the same way: comma-separated
// option values and a sequence folder with its ground truth.
#pragma once

#include <string>
#include <vector>

#include "moccd/io/sequence.hpp"
#include "moccd/rig.hpp"

namespace moccd {
namespace eval {

// The items between commas, empty ones included: "a,,b" gives {"a", "", "b"}, "" gives {""}, so
// that a caller rejects an empty item with the whole value in its message.
std::vector<std::string> split_commas(const std::string& text);

// sequence.yaml, rig.yaml and groundtruth.csv of the folder `dir`; false with "DIR: reason" in
// `error` when one of them cannot be read.
bool load_sequence_with_truth(const std::string& dir, SequenceInfo& info, Rig& rig,
                              std::vector<GroundTruthRow>& truth, std::string& error);

}  // namespace eval
}  // namespace moccd
