// load_daemon_config and validate_daemon_config on an arbitrary configuration file. An accepted
// configuration must hold only values inside the documented ranges and terminated strings.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "daemon/daemon_config.hpp"
#include "fuzz_checks.hpp"
#include "fuzz_file.hpp"

namespace {

bool terminated(const char* text, std::size_t size) { return std::memchr(text, '\0', size) != nullptr; }

void check_accepted(const moccd::daemon::DaemonConfig& c) {
  using moccd::fuzz::broken;
  if (!terminated(c.sequence_dir, sizeof c.sequence_dir) || !terminated(c.rig_file, sizeof c.rig_file) ||
      !terminated(c.destination, sizeof c.destination) || !terminated(c.key_file, sizeof c.key_file) ||
      !terminated(c.session_file, sizeof c.session_file))
    broken("a path is not terminated");
  if (c.opencv_file_count < 0 || c.opencv_file_count > moccd::capacity::kMaxCameras) broken("opencv files");
  if (c.faults.count < 0 || c.faults.count > moccd::capacity::kMaxFaultEvents) broken("fault count");
  const moccd::TrackerConfig& t = c.tracker;
  if (t.model_count < 1 || t.model_count > moccd::capacity::kMaxFilters) broken("model count");
  if (!(t.nominal_frame_interval > 0) || !std::isfinite(t.nominal_frame_interval)) broken("frame interval");
  if (!t.prior_sigma.allFinite() || !t.initial_sigma.allFinite()) broken("sigmas");
  if (!c.initial_pose.allFinite()) broken("initial pose");
  if (c.stall_timeout_ms < 20 || c.status_interval_ms < 100 || c.camera_back_sets < 1) broken("health intervals");
  // max_skew_ns 0: health.max_skew_ms not given (the screen follows the pairing); given, at least 10 us.
  if (!(c.screen.min_tile_correlation >= 0 && c.screen.min_tile_correlation <= 0.95) ||
      (c.screen.max_skew_ns != 0 && c.screen.max_skew_ns < 10000))
    broken("camera screen");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = moccd::fuzz::write_input("moccd-trackd.yaml", data, size);
  static moccd::daemon::DaemonConfig config;
  config = moccd::daemon::DaemonConfig{};
  moccd::Message error;
  if (!moccd::ok(moccd::daemon::load_daemon_config(path.c_str(), config, error))) {
    if (error.empty()) moccd::fuzz::broken("a failed read gave no message");
    return 0;
  }
  check_accepted(config);
  for (bool replay : {false, true}) {
    error.clear();
    if (!moccd::ok(moccd::daemon::validate_daemon_config(config, replay, error)) && error.empty())
      moccd::fuzz::broken("a failed validation gave no message");
  }
  return 0;
}
