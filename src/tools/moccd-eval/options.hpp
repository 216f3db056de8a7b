// Command line of moccd-eval.
#pragma once

#include <string>
#include <vector>

#include "moccd/eval/tracker_settings.hpp"
#include "moccd/kinematic_filter.hpp"

namespace moccd {
namespace eval {

struct EvalOptions {
  std::string method = "moccd";  // moccd | pf | ac
  // The bank, in the order given; the default is the paper's best variant.
  std::vector<MotionModel> filters = {MotionModel::kConstantAcceleration,
                                      MotionModel::kConstantVelocity,
                                      MotionModel::kConstantPosition};
  std::vector<int> cameras;  // empty: every camera of each sequence's rig in tracker.camera_mask
  // --config FILE's tracker: section, then every --set KEY=VALUE, then --filters and --cameras
  // (which win over tracker.filters and tracker.camera_mask): the moccd tracker's configuration.
  // filters and the camera mask agree with the bank and the cameras above once parsed.
  std::string config_file;
  std::vector<std::string> assignments;  // the --set values, in the order given
  TrackerSettings tracker;
  std::string json_file, plot_file, overlay_dir, trace_file;
  std::string bank_trace_file;  // --bank-trace: every instance of the MOCCD bank, every frame
  int overlay_every = 10;  // with --overlay: every Nth frame (1: all)
  int threads = 0;         // 0: all cores
  bool help = false;
  std::vector<std::string> sequence_dirs;
};

// Parses argv. false with a reason in `error` on an unknown option, a missing or bad value, or no
// sequence. --help sets help and needs nothing else.
bool parse_options(int argc, const char* const argv[], EvalOptions& options, std::string& error);

const char* usage_text();

std::string filters_text(const std::vector<MotionModel>& filters);  // "ca,cv,cp"
std::string cameras_text(const std::vector<int>& cameras);          // "0,1" or "all"

}  // namespace eval
}  // namespace moccd
