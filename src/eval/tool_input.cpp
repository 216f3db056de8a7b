#include "moccd/eval/tool_input.hpp"

namespace moccd {
namespace eval {

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> items;
  std::string item;
  for (const char c : text) {
    if (c == ',') {
      items.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  items.push_back(item);
  return items;
}

bool load_sequence_with_truth(const std::string& dir, SequenceInfo& info, Rig& rig,
                              std::vector<GroundTruthRow>& truth, std::string& error) {
  std::string reason;
  if (!ok(load_sequence(dir, info, rig, reason)) || !ok(load_ground_truth(dir, truth, reason))) {
    error = dir + ": " + reason;
    return false;
  }
  return true;
}

}  // namespace eval
}  // namespace moccd
