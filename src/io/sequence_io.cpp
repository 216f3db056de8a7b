#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "moccd/io/rig_io.hpp"
#include "moccd/io/sequence.hpp"

namespace moccd {
namespace {

// Files larger than these are not what the format describes; refuse them before parsing.
constexpr long kMaxSequenceYamlBytes = 1L << 20;
constexpr long kMaxGroundTruthBytes = 64L << 20;

const char* kGroundTruthHeader = "frame,p1_x,p1_y,p1_z,p2_x,p2_y,p2_z,p3_x,p3_y,p3_z";

std::string strip_slash(const std::string& dir) {
  std::string d = dir;
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  return d;
}

// Reads a whole file of at most max_bytes into text.
Status read_text_file(const std::string& path, long max_bytes, std::string& text,
                      std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    const int e = errno;
    error = path + ": cannot open: " + std::strerror(e);
    return e == ENOENT ? Status::kMissing : Status::kIoError;
  }
  text.clear();
  char buffer[65536];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) {
    text.append(buffer, n);
    if (static_cast<long>(text.size()) > max_bytes) {
      std::fclose(f);
      error = path + ": larger than " + std::to_string(max_bytes) + " bytes";
      return Status::kFormatError;
    }
  }
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) {
    error = path + ": read failed";
    return Status::kIoError;
  }
  return Status::kOk;
}

std::string at_line(const std::string& path, const YAML::Node& node) {
  return path + ":" + std::to_string(node.Mark().line + 1) + ": ";
}

bool finite_number(const YAML::Node& node, double* value) {
  if (!node.IsScalar()) return false;
  try {
    *value = node.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return std::isfinite(*value);
}

Status require_number(const std::string& path, const YAML::Node& root, const char* key,
                      double* value, std::string& error) {
  const YAML::Node node = root[key];
  if (!node) {
    error = path + ": missing key '" + key + "'";
    return Status::kFormatError;
  }
  if (!finite_number(node, value)) {
    error = at_line(path, node) + "'" + key + "' must be a finite number";
    return Status::kFormatError;
  }
  return Status::kOk;
}

Status optional_string(const std::string& path, const YAML::Node& root, const char* key,
                       std::string* value, std::string& error) {
  const YAML::Node node = root[key];
  if (!node) return Status::kOk;
  if (!node.IsScalar()) {
    error = at_line(path, node) + "'" + key + "' must be a string";
    return Status::kFormatError;
  }
  *value = node.as<std::string>();
  return Status::kOk;
}

Status parse_sequence_yaml(const std::string& path, const std::string& text, SequenceInfo& info,
                           std::string& error) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    error = path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg;
    return Status::kFormatError;
  }
  if (!root.IsMap()) {
    error = path + ": the top level must be a map";
    return Status::kFormatError;
  }
  Status s = Status::kOk;
  double version = 0;
  if (!ok(s = require_number(path, root, "version", &version, error))) return s;
  if (version != 1) {
    error = at_line(path, root["version"]) + "version " + root["version"].as<std::string>() +
            " is not supported (only 1)";
    return Status::kUnsupported;
  }
  if (!root["name"] || !root["name"].IsScalar() || root["name"].as<std::string>().empty()) {
    error = path + ": 'name' must be a non-empty string";
    return Status::kFormatError;
  }
  info.name = root["name"].as<std::string>();

  double frames = 0;
  if (!ok(s = require_number(path, root, "frames", &frames, error))) return s;
  if (frames < 1 || frames > 10000000 || frames != std::floor(frames)) {
    error = at_line(path, root["frames"]) + "'frames' must be a whole number >= 1";
    return Status::kFormatError;
  }
  info.frames = static_cast<int>(frames);

  if (!ok(s = require_number(path, root, "fps", &info.fps, error))) return s;
  if (info.fps <= 0 || info.fps > 10000) {
    error = at_line(path, root["fps"]) + "'fps' must be in (0, 10000]";
    return Status::kFormatError;
  }

  double forearm = 0, hand = 0;
  if (!ok(s = require_number(path, root, "forearm_length", &forearm, error))) return s;
  if (!ok(s = require_number(path, root, "hand_length", &hand, error))) return s;
  if (forearm <= 0.05 || forearm >= 1.0) {
    error = at_line(path, root["forearm_length"]) + "'forearm_length' must be in (0.05, 1) m";
    return Status::kFormatError;
  }
  if (hand <= 0.03 || hand >= 0.6) {
    error = at_line(path, root["hand_length"]) + "'hand_length' must be in (0.03, 0.6) m";
    return Status::kFormatError;
  }
  info.person.forearm_length = forearm;
  info.person.hand_length = hand;

  const YAML::Node init = root["init"];
  if (!init) {
    error = path + ": missing key 'init'";
    return Status::kFormatError;
  }
  if (!init.IsSequence() || init.size() != static_cast<std::size_t>(kPhiDim)) {
    error = at_line(path, init) + "'init' must be a list of " + std::to_string(kPhiDim) +
            " numbers [p1x, p1y, p1z, alpha1, beta1, alpha2, beta2, r1, r4]";
    return Status::kFormatError;
  }
  for (int i = 0; i < kPhiDim; ++i) {
    double v = 0;
    if (!finite_number(init[static_cast<std::size_t>(i)], &v)) {
      error = at_line(path, init) + "'init' entry " + std::to_string(i) + " is not a finite number";
      return Status::kFormatError;
    }
    info.init(i) = v;
  }
  if (info.init(kR1) <= 0 || info.init(kR4) <= 0) {
    error = at_line(path, init) + "'init' radii r1 and r4 must be positive";
    return Status::kFormatError;
  }
  if (!ok(s = optional_string(path, root, "configuration", &info.configuration, error))) return s;
  if (!ok(s = optional_string(path, root, "motion", &info.motion, error))) return s;
  return Status::kOk;
}

// Parses one CSV row of `expected` numbers.
bool parse_row(const std::string& line, double* values, int expected) {
  const char* p = line.c_str();
  for (int i = 0; i < expected; ++i) {
    char* end = nullptr;
    errno = 0;
    values[i] = std::strtod(p, &end);
    if (end == p || errno == ERANGE || !std::isfinite(values[i])) return false;
    p = end;
    while (*p == ' ' || *p == '\t') ++p;
    if (i + 1 < expected) {
      if (*p != ',') return false;
      ++p;
    }
  }
  while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
  return *p == '\0';
}

}  // namespace

std::string sequence_file(const std::string& dir, const char* file_name) {
  return strip_slash(dir) + "/" + file_name;
}

bool frame_image_path(const char* dir, int camera, int frame, char* out, std::size_t size) {
  const int n = std::snprintf(out, size, "%s/cam%d/%06d.pgm", dir, camera, frame);
  return n >= 0 && static_cast<std::size_t>(n) < size;
}

Status load_sequence(const std::string& dir, SequenceInfo& info, Rig& rig, std::string& error) {
  info = SequenceInfo{};
  info.dir = strip_slash(dir);
  const std::string path = sequence_file(dir, "sequence.yaml");
  std::string text;
  Status s = read_text_file(path, kMaxSequenceYamlBytes, text, error);
  if (!ok(s)) return s;
  if (!ok(s = parse_sequence_yaml(path, text, info, error))) return s;
  if (!ok(s = load_rig(sequence_file(dir, "rig.yaml"), rig, error))) return s;
  info.camera_count = rig.camera_count;
  return Status::kOk;
}

Status load_ground_truth(const std::string& dir, std::vector<GroundTruthRow>& rows,
                         std::string& error) {
  rows.clear();
  const std::string path = sequence_file(dir, "groundtruth.csv");
  std::string text;
  const Status s = read_text_file(path, kMaxGroundTruthBytes, text, error);
  if (!ok(s)) return s;
  std::istringstream lines(text);
  std::string line;
  int line_number = 0;
  int previous_frame = -1;
  while (std::getline(lines, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      if (line != kGroundTruthHeader) {
        error = path + ":1: header must be '" + kGroundTruthHeader + "'";
        return Status::kFormatError;
      }
      continue;
    }
    if (line.empty()) continue;
    double v[10];
    if (!parse_row(line, v, 10)) {
      error = path + ":" + std::to_string(line_number) + ": expected 10 comma-separated numbers";
      return Status::kFormatError;
    }
    if (v[0] < 0 || v[0] != std::floor(v[0]) || v[0] > 1e7) {
      error = path + ":" + std::to_string(line_number) + ": frame must be a whole number >= 0";
      return Status::kFormatError;
    }
    const int frame = static_cast<int>(v[0]);
    if (frame <= previous_frame) {
      error = path + ":" + std::to_string(line_number) + ": frame " + std::to_string(frame) +
              " does not follow frame " + std::to_string(previous_frame);
      return Status::kFormatError;
    }
    previous_frame = frame;
    GroundTruthRow row;
    row.frame = frame;
    row.points.p1 = Vec3(v[1], v[2], v[3]);
    row.points.p2 = Vec3(v[4], v[5], v[6]);
    row.points.p3 = Vec3(v[7], v[8], v[9]);
    rows.push_back(row);
  }
  if (line_number == 0) {
    error = path + ": empty file (the header line is missing)";
    return Status::kFormatError;
  }
  return Status::kOk;
}

Status save_sequence_info(const std::string& dir, const SequenceInfo& info, std::string& error) {
  const std::string path = sequence_file(dir, "sequence.yaml");
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    error = path + ": cannot create: " + std::strerror(errno);
    return Status::kIoError;
  }
  std::fprintf(f, "version: 1\nname: %s\nframes: %d\nfps: %.10g\n", info.name.c_str(),
               info.frames, info.fps);
  std::fprintf(f, "forearm_length: %.10g\nhand_length: %.10g\n", info.person.forearm_length,
               info.person.hand_length);
  std::fprintf(f, "init: [");
  for (int i = 0; i < kPhiDim; ++i) std::fprintf(f, "%s%.6f", i ? ", " : "", info.init(i));
  std::fprintf(f, "]   # coarse phi at frame 0, not the ground truth\n");
  if (!info.configuration.empty()) std::fprintf(f, "configuration: %s\n", info.configuration.c_str());
  if (!info.motion.empty()) std::fprintf(f, "motion: %s\n", info.motion.c_str());
  const bool failed = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed) {
    error = path + ": write failed";
    return Status::kIoError;
  }
  return Status::kOk;
}

Status save_ground_truth(const std::string& dir, const std::vector<GroundTruthRow>& rows,
                         std::string& error) {
  const std::string path = sequence_file(dir, "groundtruth.csv");
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    error = path + ": cannot create: " + std::strerror(errno);
    return Status::kIoError;
  }
  std::fprintf(f, "%s\n", kGroundTruthHeader);
  for (const GroundTruthRow& row : rows) {
    const LimbPoints& p = row.points;
    std::fprintf(f, "%d,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", row.frame, p.p1.x(),
                 p.p1.y(), p.p1.z(), p.p2.x(), p.p2.y(), p.p2.z(), p.p3.x(), p.p3.y(), p.p3.z());
  }
  const bool failed = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed) {
    error = path + ": write failed";
    return Status::kIoError;
  }
  return Status::kOk;
}

}  // namespace moccd
