#include "options.hpp"

#include <cerrno>
#include <cstdlib>

#include "moccd/capacity.hpp"
#include "moccd/eval/tool_input.hpp"

namespace moccd {
namespace eval {
namespace {

bool parse_int(const std::string& text, long low, long high, long& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtol(text.c_str(), &end, 10);
  return errno == 0 && end != nullptr && *end == '\0' && value >= low && value <= high &&
         text.find_first_not_of("0123456789") == std::string::npos;
}

bool parse_filters(const std::string& text, std::vector<MotionModel>& filters, std::string& error) {
  filters.clear();
  for (const std::string& name : split_commas(text)) {
    MotionModel model;
    if (name == "cp") {
      model = MotionModel::kConstantPosition;
    } else if (name == "cv") {
      model = MotionModel::kConstantVelocity;
    } else if (name == "ca") {
      model = MotionModel::kConstantAcceleration;
    } else {
      error = "--filters " + text + ": '" + name + "' is not one of cp, cv, ca";
      return false;
    }
    for (const MotionModel m : filters) {
      if (m == model) {
        error = "--filters " + text + ": '" + name + "' given twice";
        return false;
      }
    }
    filters.push_back(model);
  }
  return true;
}

bool parse_cameras(const std::string& text, std::vector<int>& cameras, std::string& error) {
  cameras.clear();
  for (const std::string& item : split_commas(text)) {
    long index = 0;
    if (!parse_int(item, 0, capacity::kMaxCameras - 1, index)) {
      error = "--cameras " + text + ": '" + item + "' is not a camera index 0.." +
              std::to_string(capacity::kMaxCameras - 1);
      return false;
    }
    for (const int c : cameras) {
      if (c == index) {
        error = "--cameras " + text + ": camera " + item + " given twice";
        return false;
      }
    }
    cameras.push_back(static_cast<int>(index));
  }
  return true;
}

// --config, then --set, then --filters and --cameras: the tracker's configuration, and the bank
// and cameras the report names taken from it where the command line did not give them.
bool apply_tracker_settings(EvalOptions& o, bool filters_given, std::string& error) {
  if ((!o.config_file.empty() || !o.assignments.empty()) && o.method != "moccd") {
    error = "--config and --set set the moccd tracker: not for --method " + o.method;
    return false;
  }
  if (!o.config_file.empty() && !o.tracker.load_file(o.config_file, error)) return false;
  for (const std::string& assignment : o.assignments) {
    if (!o.tracker.assign(assignment, error)) return false;
  }
  TrackerConfig& t = o.tracker.config();
  if (filters_given) {
    t.model_count = static_cast<int>(o.filters.size());
    for (int i = 0; i < t.model_count; ++i) t.models[i] = o.filters[static_cast<std::size_t>(i)];
  } else {
    o.filters.assign(t.models, t.models + t.model_count);
  }
  if (!o.cameras.empty()) {
    t.camera_mask = 0;
    for (const int c : o.cameras) t.camera_mask = static_cast<std::uint8_t>(t.camera_mask | (1u << c));
  }
  return o.tracker.check(error);
}

}  // namespace

const char* usage_text() {
  return "usage: moccd-eval [options] SEQUENCE_DIR...\n"
         "Runs a tracking method on every sequence (dataset-format.md) through the file HAL and\n"
         "scores it as the paper's section 5.2 does: mean distance to the ground truth per\n"
         "sequence and point, five buckets, recognition rate.\n"
         "\n"
         "options:\n"
         "  --method moccd|pf|ac   method to run (default moccd; pf: particle filter, ac: 3D\n"
         "                         active contours)\n"
         "  --filters LIST         Kalman filter bank, comma-separated subset of cp,cv,ca in the\n"
         "                         order of the bank (default ca,cv,cp); used by moccd and ac\n"
         "  --cameras LIST         comma-separated camera indices to use, e.g. 0,1 (default all,\n"
         "                         or those of tracker.camera_mask from --config or --set)\n"
         "  --config FILE          moccd's tracker settings from the tracker: section of FILE;\n"
         "                         its other sections are not read, so the daemon's configuration\n"
         "                         file works as it is (tracker.parallel_instances is checked but\n"
         "                         not used: sequences run on threads instead)\n"
         "  --set KEY=VALUE        one tracker setting by its dotted key, applied after --config,\n"
         "                         e.g. --set tracker.moccd.max_iterations=10; repeatable. The\n"
         "                         keys, ranges and checks are the daemon's (see\n"
         "                         config/moccd-trackd.example.yaml). --filters and --cameras,\n"
         "                         when given, win over tracker.filters and tracker.camera_mask\n"
         "                         of --config and --set. moccd only\n"
         "  --json FILE            write the report as JSON\n"
         "  --plot FILE            write the histogram (SVG; PNG when FILE ends in .png)\n"
         "  --overlay DIR          write PNG images of each camera with the fitted contour and the\n"
         "                         ground truth, DIR/<sequence>/cam<c>_<frame>.png\n"
         "  --overlay-every N      with --overlay: every Nth frame (default 10; 1: all frames)\n"
         "  --trace FILE           write one CSV row per sequence and frame: state, winning\n"
         "                         model, quality figures, the error of p1, p2, p3 (m) and\n"
         "                         the estimate (p1, p2, p3 in m, angles in rad, radii in m),\n"
         "                         each point's standard deviation along its least certain\n"
         "                         direction as the published point_cov gives it (m)\n"
         "  --bank-trace FILE      with --method moccd: one CSV row per sequence, frame and filter\n"
         "                         of the bank: where the instance started (its filter's\n"
         "                         prediction) and where its fit ended, each as the error of\n"
         "                         p1, p2, p3 (m), with the fit's quality figures and whether it\n"
         "                         won: which filter's start or fit went wrong\n"
         "  --threads N            sequences run in parallel on N threads (default: all cores;\n"
         "                         1 for timing)\n"
         "  --help                 this text\n"
         "\n"
         "exit status: 0 done; 1 a sequence could not be read or run; 2 bad command line\n";
}

bool parse_options(int argc, const char* const argv[], EvalOptions& o, std::string& error) {
  bool filters_given = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      o.help = true;
      return true;
    }
    if (arg.size() < 2 || arg.compare(0, 2, "--") != 0) {
      o.sequence_dirs.push_back(arg);
      continue;
    }
    if (arg == "--") {
      for (++i; i < argc; ++i) o.sequence_dirs.push_back(argv[i]);
      break;
    }
    // --name VALUE or --name=VALUE
    std::string name = arg, value;
    bool have_value = false;
    const std::size_t eq = arg.find('=');
    if (eq != std::string::npos) {
      name = arg.substr(0, eq);
      value = arg.substr(eq + 1);
      have_value = true;
    }
    static const char* const kWithValue[] = {"--method", "--filters", "--cameras", "--json",
                                             "--plot", "--overlay", "--overlay-every",
                                             "--threads", "--trace", "--bank-trace",
                                             "--config", "--set"};
    bool known = false;
    for (const char* k : kWithValue) known = known || name == k;
    if (!known) {
      error = "unknown option '" + arg + "' (see --help)";
      return false;
    }
    if (!have_value) {
      if (i + 1 >= argc) {
        error = name + " needs a value (see --help)";
        return false;
      }
      value = argv[++i];
    }
    if (value.empty()) {
      error = name + " needs a non-empty value";
      return false;
    }
    long number = 0;
    if (name == "--method") {
      if (value != "moccd" && value != "pf" && value != "ac") {
        error = "--method " + value + ": not one of moccd, pf, ac";
        return false;
      }
      o.method = value;
    } else if (name == "--filters") {
      if (!parse_filters(value, o.filters, error)) return false;
      filters_given = true;
    } else if (name == "--config") {
      if (!o.config_file.empty()) {
        error = "--config given twice";
        return false;
      }
      o.config_file = value;
    } else if (name == "--set") {
      o.assignments.push_back(value);
    } else if (name == "--cameras") {
      if (!parse_cameras(value, o.cameras, error)) return false;
    } else if (name == "--json") {
      o.json_file = value;
    } else if (name == "--plot") {
      o.plot_file = value;
    } else if (name == "--trace") {
      o.trace_file = value;
    } else if (name == "--bank-trace") {
      o.bank_trace_file = value;
    } else if (name == "--overlay") {
      o.overlay_dir = value;
    } else if (name == "--overlay-every") {
      if (!parse_int(value, 1, 1000000, number)) {
        error = "--overlay-every " + value + ": not a whole number from 1";
        return false;
      }
      o.overlay_every = static_cast<int>(number);
    } else if (name == "--threads") {
      if (!parse_int(value, 1, 1024, number)) {
        error = "--threads " + value + ": not a whole number from 1 to 1024";
        return false;
      }
      o.threads = static_cast<int>(number);
    }
  }
  if (o.sequence_dirs.empty()) {
    error = "no SEQUENCE_DIR given (see --help)";
    return false;
  }
  if (!o.bank_trace_file.empty() && o.method != "moccd") {
    error = "--bank-trace needs --method moccd (the other methods have no bank of MOCCDs)";
    return false;
  }
  return apply_tracker_settings(o, filters_given, error);
}

std::string filters_text(const std::vector<MotionModel>& filters) {
  std::string text;
  for (const MotionModel m : filters) text += (text.empty() ? "" : ",") + std::string(motion_model_name(m));
  return text;
}

std::string cameras_text(const std::vector<int>& cameras) {
  if (cameras.empty()) return "all";
  std::string text;
  for (const int c : cameras) text += (text.empty() ? "" : ",") + std::to_string(c);
  return text;
}

}  // namespace eval
}  // namespace moccd
