#include "moccd/io/config_reader.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace moccd {

void ConfigReader::fail(const std::string& key, const char* what) {
  error_.set("%s: %s: %s", source_, key.c_str(), what);
  throw ConfigError{};
}

void ConfigReader::known_keys(const YAML::Node& map, const std::string& where,
                              std::initializer_list<const char*> keys) {
  if (!map.IsMap()) fail(where.empty() ? "(top level)" : where, "must be a mapping");
  for (const auto& entry : map) {
    const std::string name = entry.first.as<std::string>();
    bool known = false;
    for (const char* k : keys) known = known || name == k;
    if (!known) fail(join(where, name), "unknown key");
  }
}

double ConfigReader::real(const YAML::Node& node, const std::string& key, double min, double max) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number");
  }
  if (!std::isfinite(v) || v < min || v > max) {
    char what[96];
    std::snprintf(what, sizeof what, "must be in [%g, %g]", min, max);
    fail(key, what);
  }
  return v;
}

int ConfigReader::integer(const YAML::Node& node, const std::string& key, long min, long max) {
  long v = 0;
  try {
    v = node.as<long>();
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer");
  }
  if (v < min || v > max) {
    char what[96];
    std::snprintf(what, sizeof what, "must be in [%ld, %ld]", min, max);
    fail(key, what);
  }
  return static_cast<int>(v);
}

bool ConfigReader::boolean(const YAML::Node& node, const std::string& key) {
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
  }
}

std::string ConfigReader::text(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) fail(key, "must be a string");
  return node.as<std::string>();
}

void ConfigReader::path(const YAML::Node& node, const std::string& key, char* out, std::size_t size) {
  const std::string s = text(node, key);
  if (s.empty()) fail(key, "must not be empty");
  if (s.size() >= size) fail(key, "is too long");
  std::memcpy(out, s.c_str(), s.size() + 1);
}

void ConfigReader::phi(const YAML::Node& node, const std::string& key, Phi& out, double min, double max) {
  if (!node.IsSequence() || node.size() != static_cast<std::size_t>(kPhiDim))
    fail(key, "must be a list of 9 numbers [p1x, p1y, p1z, alpha1, beta1, alpha2, beta2, r1, r4]");
  for (int i = 0; i < kPhiDim; ++i)
    out[i] = real(node[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]", min, max);
}

}  // namespace moccd
