// Reading checked values out of a YAML configuration (init only: it allocates freely). Every
// failure names the key in the caller's Message and throws ConfigError, so a reader of many keys
// stays a plain sequence of reads; the caller catches ConfigError once around the whole read.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <initializer_list>
#include <string>

#include "moccd/status.hpp"
#include "moccd/types.hpp"

namespace moccd {

// A failed check: the message is already in the reader's Message.
struct ConfigError {};

class ConfigReader {
 public:
  // Messages read "<source>: <key>: <what>"; the daemon's source is "config".
  explicit ConfigReader(Message& error, const char* source = "config") : error_(error), source_(source) {}

  [[noreturn]] void fail(const std::string& key, const char* what);

  // Every key of `map` (at `where`, "" for the top level) is one of `keys`.
  void known_keys(const YAML::Node& map, const std::string& where,
                  std::initializer_list<const char*> keys);

  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

  double real(const YAML::Node& node, const std::string& key, double min, double max);
  int integer(const YAML::Node& node, const std::string& key, long min, long max);
  bool boolean(const YAML::Node& node, const std::string& key);
  std::string text(const YAML::Node& node, const std::string& key);
  // A non-empty string that fits out[size] with its terminator.
  void path(const YAML::Node& node, const std::string& key, char* out, std::size_t size);
  // A list of 9 numbers, each in [min, max].
  void phi(const YAML::Node& node, const std::string& key, Phi& out, double min, double max);

 private:
  Message& error_;
  const char* source_;
};

}  // namespace moccd
