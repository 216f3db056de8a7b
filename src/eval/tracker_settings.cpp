#include "moccd/eval/tracker_settings.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "moccd/io/config_reader.hpp"

namespace moccd {
namespace eval {

bool TrackerSettings::apply(const YAML::Node& section, const char* source, std::string& error) {
  Message message;
  ConfigReader reader(message, source);
  try {
    read_tracker_section(reader, section, config_, parallel_instances_);
  } catch (const ConfigError&) {
    error = message.c_str();
    return false;
  }
  // read_tracker_section took every key: record them.
  for (const auto& entry : section) {
    const std::string name = entry.first.as<std::string>();
    std::vector<std::string> keys;
    if (name == "moccd") {
      for (const auto& inner : entry.second) keys.push_back("tracker.moccd." + inner.first.as<std::string>());
    } else {
      keys.push_back("tracker." + name);
    }
    for (const std::string& key : keys) {
      if (!given(key)) given_.push_back(key);
    }
  }
  return true;
}

bool TrackerSettings::load_file(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "config " + path + ": " + std::strerror(errno);
    return false;
  }
  std::string text;
  char chunk[4096];
  while (text.size() <= kMaxTrackerFileBytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxTrackerFileBytes) {
    error = "config " + path + ": larger than " + std::to_string(kMaxTrackerFileBytes) + " bytes";
    return false;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    error = "config " + path + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (!root.IsMap() || !root["tracker"]) {
    error = "config " + path + ": tracker: no such section (only the tracker: section is read)";
    return false;
  }
  const std::string source = "config " + path;
  return apply(root["tracker"], source.c_str(), error);
}

bool TrackerSettings::assign(const std::string& assignment, std::string& error) {
  const std::size_t eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  const std::string where = "--set " + assignment;
  if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size()) {
    error = where + ": not KEY=VALUE (e.g. tracker.moccd.max_iterations=10)";
    return false;
  }
  const std::string prefix = "tracker.";
  if (key.compare(0, prefix.size(), prefix) != 0 || key.size() == prefix.size()) {
    error = where + ": " + key + ": only keys of the tracker: section (tracker.NAME, tracker.moccd.NAME)";
    return false;
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    error = where + ": " + key + ": the value is not YAML: " + e.msg;
    return false;
  }
  // The dotted key as nested maps: tracker.moccd.max_iterations=10 is {moccd: {max_iterations: 10}}.
  const std::string rest = key.substr(prefix.size());
  const std::size_t dot = rest.find('.');
  YAML::Node section(YAML::NodeType::Map);
  if (dot == std::string::npos) {
    section[rest] = value;
  } else if (rest.find('.', dot + 1) == std::string::npos && dot > 0 && dot + 1 < rest.size()) {
    section[rest.substr(0, dot)][rest.substr(dot + 1)] = value;
  } else {
    error = "--set: " + key + ": unknown key";
    return false;
  }
  return apply(section, "--set", error);
}

bool TrackerSettings::check(std::string& error) const {
  Message message;
  if (ok(check_tracker_config(config_, message))) return true;
  error = message.c_str();
  return false;
}

bool TrackerSettings::given(const std::string& key) const {
  for (const std::string& k : given_) {
    if (k == key) return true;
  }
  return false;
}

std::vector<TrackerSetting> TrackerSettings::changed() const {
  const std::vector<TrackerSetting> now = tracker_settings(config_);
  const std::vector<TrackerSetting> defaults = tracker_settings(TrackerConfig{});
  std::vector<TrackerSetting> out;
  for (std::size_t i = 0; i < now.size(); ++i) {
    if (given(now[i].key) || now[i].yaml != defaults[i].yaml) out.push_back(now[i]);
  }
  return out;
}

std::string settings_text(const std::vector<TrackerSetting>& settings) {
  if (settings.empty()) return "defaults";
  std::string text;
  for (const TrackerSetting& s : settings) text += (text.empty() ? "" : " ") + s.key + "=" + s.yaml;
  return text;
}

}  // namespace eval
}  // namespace moccd
