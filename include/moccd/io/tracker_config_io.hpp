// The `tracker:` section of a configuration file (config/moccd-trackd.example.yaml documents
// every key): read by the daemon as part of its whole file and by the evaluation tools on their
// own, with the same keys, ranges and messages. Init only: this code allocates freely.
#pragma once

#include <string>
#include <vector>

#include "moccd/io/config_reader.hpp"
#include "moccd/status.hpp"
#include "moccd/tracker.hpp"

namespace moccd {

// Reads the section `node` (the value of `tracker:`) over the values already in `tracker`.
// parallel_instances is the daemon's choice of threads, not part of TrackerConfig. Throws
// ConfigError with the message, naming the key, in the reader's Message.
void read_tracker_section(ConfigReader& reader, const YAML::Node& node, TrackerConfig& tracker,
                          bool& parallel_instances);

// The checks across keys (a minimum against its maximum), once every key has been read.
Status check_tracker_config(const TrackerConfig& tracker, Message& error);

// One key of the section and its value in a TrackerConfig.
struct TrackerSetting {
  std::string key;   // dotted: "tracker.moccd.max_iterations"
  std::string yaml;  // the value as read_tracker_section reads it back: "20", "[ca, cv, cp]"
  bool numeric = false;
  double number = 0;  // when numeric
};

// Every key of the section that TrackerConfig holds (all but tracker.parallel_instances) with its
// value in `tracker`: the top-level keys as the example file orders them, then the MOCCD's
// integers and reals.
std::vector<TrackerSetting> tracker_settings(const TrackerConfig& tracker);

}  // namespace moccd
