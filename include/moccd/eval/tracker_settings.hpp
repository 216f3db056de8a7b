// The tracker settings an evaluation tool takes on its command line: a configuration file whose
// `tracker:` section alone is read (the daemon's own file works as it is), then KEY=VALUE
// assignments of that section's dotted keys. Both go through read_tracker_section, so the keys,
// ranges and messages are the daemon's.
#pragma once

#include <string>
#include <vector>

#include "moccd/io/tracker_config_io.hpp"
#include "moccd/tracker.hpp"

namespace moccd {
namespace eval {

// Larger than any configuration a person writes; a bigger file is a wrong file.
inline constexpr std::size_t kMaxTrackerFileBytes = 1 << 20;

class TrackerSettings {
 public:
  // The file's tracker: section over the current settings. false with the reason (naming the file
  // and the key) when the file cannot be read, is not YAML, has no tracker: section or a bad key.
  bool load_file(const std::string& path, std::string& error);

  // "tracker.moccd.max_iterations=10": VALUE is read as YAML ("[cv, ca]" is a list). false with
  // the reason naming the key on bad syntax, an unknown key or a value out of range.
  bool assign(const std::string& assignment, std::string& error);

  // The checks across keys (a minimum against its maximum), once everything is applied.
  bool check(std::string& error) const;

  TrackerConfig& config() { return config_; }
  const TrackerConfig& config() const { return config_; }

  // Dotted keys given by load_file or assign, each once, in the order first given.
  const std::vector<std::string>& given_keys() const { return given_; }
  bool given(const std::string& key) const;

  // The settings a report records: every key given and every one that differs from the
  // defaults, with the value in config().
  std::vector<TrackerSetting> changed() const;

 private:
  bool apply(const YAML::Node& section, const char* source, std::string& error);

  TrackerConfig config_;
  bool parallel_instances_ = false;  // read and checked, as the daemon does; a tool runs no instance threads
  std::vector<std::string> given_;
};

// "tracker.moccd.max_iterations=10 tracker.moccd.samples_per_camera=24", or "defaults".
std::string settings_text(const std::vector<TrackerSetting>& settings);

}  // namespace eval
}  // namespace moccd
