#include "moccd/io/tracker_config_io.hpp"

#include <cstdio>
#include <cstdlib>

#include "moccd/capacity.hpp"

namespace moccd {
namespace {

struct RealParam {
  const char* name;
  Real MoccdParams::*member;
  double min, max;
};
struct IntParam {
  const char* name;
  int MoccdParams::*member;
  long min, max;
};

// The MOCCD's tuning parameters, under the names of moccd_params.hpp.
const RealParam kMoccdReals[] = {
    {"pixel_step", &MoccdParams::pixel_step, 0.25, 4},
    {"min_sigma_px", &MoccdParams::min_sigma_px, 0.01, 100},
    {"max_sigma_px", &MoccdParams::max_sigma_px, 0.1, 1000},
    {"sigma_quantum", &MoccdParams::sigma_quantum, 0, 0.5},
    {"gamma1", &MoccdParams::gamma1, 0, 1},
    {"gamma2", &MoccdParams::gamma2, 0.1, 100},
    {"gamma3", &MoccdParams::gamma3, 0.1, 100},
    {"gamma4", &MoccdParams::gamma4, 0, 100},
    {"smoothing_samples", &MoccdParams::smoothing_samples, 0.01, 100},
    {"variance_floor", &MoccdParams::variance_floor, 1e-12, 1},
    {"contraction", &MoccdParams::contraction, 0, 1},
    {"step_tolerance", &MoccdParams::step_tolerance, 1e-6, 10},
    {"max_step_mahalanobis", &MoccdParams::max_step_mahalanobis, 1e-3, 100},
    {"saturation_level", &MoccdParams::saturation_level, 0, 1},
    {"max_saturated_share", &MoccdParams::max_saturated_share, 0, 1},
    {"min_information", &MoccdParams::min_information, 0, 1e9},
    {"min_separation", &MoccdParams::min_separation, 0, 1e3},
    {"confirm_tolerance_px", &MoccdParams::confirm_tolerance_px, 0.01, 100},
    {"confirm_min_gain", &MoccdParams::confirm_min_gain, 0, 100},
    {"inner_reach_of_width", &MoccdParams::inner_reach_of_width, 0, 10},
    {"min_inner_reach_px", &MoccdParams::min_inner_reach_px, 0, 100},
    {"robust_tukey_c", &MoccdParams::robust_tukey_c, 0, 100},
    {"robust_min_scale_px", &MoccdParams::robust_min_scale_px, 0.01, 100},
    {"min_radius", &MoccdParams::min_radius, 0.001, 0.5},
    {"max_radius", &MoccdParams::max_radius, 0.001, 0.5},
    {"max_wrist_bend", &MoccdParams::max_wrist_bend, 0, 3.14159},
};
const IntParam kMoccdInts[] = {
    {"samples_per_camera", &MoccdParams::samples_per_camera, 4, capacity::kMaxSamplePoints},
    {"max_half_window", &MoccdParams::max_half_window, 1, (capacity::kMaxPixelsPerNormal - 1) / 2},
    {"min_half_window", &MoccdParams::min_half_window, 1, (capacity::kMaxPixelsPerNormal - 1) / 2},
    {"min_iterations", &MoccdParams::min_iterations, 1, 1000},
    {"max_iterations", &MoccdParams::max_iterations, 1, 1000},
    {"min_valid_samples_per_camera", &MoccdParams::min_valid_samples_per_camera, 1, capacity::kMaxSamplePoints},
    {"min_valid_samples_total", &MoccdParams::min_valid_samples_total, 1,
     capacity::kMaxSamplePoints * capacity::kMaxCameras},
    {"confirm_search_px", &MoccdParams::confirm_search_px, 1, 100},
};

void read_moccd(ConfigReader& r, const YAML::Node& node, MoccdParams& params) {
  if (!node.IsMap()) r.fail("tracker.moccd", "must be a mapping");
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    const std::string key = "tracker.moccd." + name;
    bool known = false;
    for (const RealParam& p : kMoccdReals) {
      if (name == p.name) {
        params.*p.member = r.real(entry.second, key, p.min, p.max);
        known = true;
      }
    }
    for (const IntParam& p : kMoccdInts) {
      if (name == p.name) {
        params.*p.member = r.integer(entry.second, key, p.min, p.max);
        known = true;
      }
    }
    if (name == "hand_outline") {
      const std::string v = r.text(entry.second, key);
      if (v == "paper") params.hand_outline = HandOutline::kPaper;
      else if (v == "pointing") params.hand_outline = HandOutline::kPointing;
      else r.fail(key, "must be paper or pointing");
      known = true;
    }
    if (!known) r.fail(key, "unknown key");
  }
}

// The shortest decimal that reads back as the same double.
std::string real_text(double v) {
  char text[32];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  return text;
}

TrackerSetting number_setting(const std::string& key, double v, bool integer) {
  TrackerSetting s;
  s.key = key;
  s.yaml = integer ? std::to_string(static_cast<long>(v)) : real_text(v);
  s.numeric = true;
  s.number = v;
  return s;
}

TrackerSetting text_setting(const std::string& key, const std::string& yaml) {
  TrackerSetting s;
  s.key = key;
  s.yaml = yaml;
  return s;
}

std::string phi_text(const Phi& phi) {
  std::string text = "[";
  for (int i = 0; i < kPhiDim; ++i) text += (i == 0 ? "" : ", ") + real_text(phi[i]);
  return text + "]";
}

}  // namespace

void read_tracker_section(ConfigReader& r, const YAML::Node& node, TrackerConfig& t,
                          bool& parallel_instances) {
  r.known_keys(node, "tracker",
               {"filters", "parallel_instances", "camera_mask", "tracking_confirmation",
                "degraded_confirmation", "max_weak_seconds", "weak_valid_at_start", "min_hand_view_angle",
                "coast_frames", "reinitialisation", "nominal_fps", "prior_sigma", "prior_fps", "initial_sigma",
                "moccd"});
  if (const YAML::Node f = node["filters"]) {
    if (!f.IsSequence() || f.size() < 1 || f.size() > static_cast<std::size_t>(capacity::kMaxFilters))
      r.fail("tracker.filters", "must be a list of 1 to 3 of cp, cv, ca");
    t.model_count = static_cast<int>(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      const std::string m = r.text(f[i], "tracker.filters");
      if (m == "cp") t.models[i] = MotionModel::kConstantPosition;
      else if (m == "cv") t.models[i] = MotionModel::kConstantVelocity;
      else if (m == "ca") t.models[i] = MotionModel::kConstantAcceleration;
      else r.fail("tracker.filters", "each entry must be cp, cv or ca");
      for (std::size_t j = 0; j < i; ++j)
        if (t.models[j] == t.models[i]) r.fail("tracker.filters", "a model appears twice");
    }
  }
  if (node["parallel_instances"]) parallel_instances = r.boolean(node["parallel_instances"], "tracker.parallel_instances");
  if (node["camera_mask"])
    t.camera_mask = static_cast<std::uint8_t>(r.integer(node["camera_mask"], "tracker.camera_mask", 1, (1 << capacity::kMaxCameras) - 1));
  if (node["tracking_confirmation"])
    t.tracking_confirmation = r.real(node["tracking_confirmation"], "tracker.tracking_confirmation", 0, 1);
  if (node["degraded_confirmation"])
    t.degraded_confirmation = r.real(node["degraded_confirmation"], "tracker.degraded_confirmation", 0, 1);
  if (node["max_weak_seconds"])
    t.max_weak_seconds = r.real(node["max_weak_seconds"], "tracker.max_weak_seconds", 0, 60);
  if (node["weak_valid_at_start"])
    t.weak_valid_at_start = r.boolean(node["weak_valid_at_start"], "tracker.weak_valid_at_start");
  if (node["min_hand_view_angle"])
    t.min_hand_view_angle = r.real(node["min_hand_view_angle"], "tracker.min_hand_view_angle", 0, 1.5);
  if (node["coast_frames"]) t.coast_frames = r.integer(node["coast_frames"], "tracker.coast_frames", 0, 1000);
  if (const YAML::Node n = node["reinitialisation"]) {
    const std::string v = r.text(n, "tracker.reinitialisation");
    if (v == "last_good") t.reinitialisation = Reinitialisation::kLastGood;
    else if (v == "coarse_pose") t.reinitialisation = Reinitialisation::kCoarsePose;
    else r.fail("tracker.reinitialisation", "must be last_good or coarse_pose");
  }
  if (node["nominal_fps"]) t.nominal_frame_interval = 1.0 / r.real(node["nominal_fps"], "tracker.nominal_fps", 1, 1000);
  if (node["prior_sigma"]) r.phi(node["prior_sigma"], "tracker.prior_sigma", t.prior_sigma, 1e-6, 10);
  // 0: a constant prior (the paper's); otherwise the frame rate prior_sigma holds at.
  if (node["prior_fps"]) {
    const double fps = r.real(node["prior_fps"], "tracker.prior_fps", 0, 1000);
    t.prior_frame_interval = fps > 0 ? 1.0 / fps : 0;
  }
  if (node["initial_sigma"]) r.phi(node["initial_sigma"], "tracker.initial_sigma", t.initial_sigma, 1e-6, 10);
  if (node["moccd"]) read_moccd(r, node["moccd"], t.moccd);
}

Status check_tracker_config(const TrackerConfig& t, Message& error) {
  if (t.degraded_confirmation > t.tracking_confirmation) {
    error.set("config: tracker.degraded_confirmation: must not exceed tracker.tracking_confirmation");
    return Status::kInvalidArgument;
  }
  if (t.moccd.min_iterations > t.moccd.max_iterations) {
    error.set("config: tracker.moccd.min_iterations: must not exceed max_iterations");
    return Status::kInvalidArgument;
  }
  if (t.moccd.min_half_window > t.moccd.max_half_window) {
    error.set("config: tracker.moccd.min_half_window: must not exceed max_half_window");
    return Status::kInvalidArgument;
  }
  if (t.moccd.min_radius >= t.moccd.max_radius) {
    error.set("config: tracker.moccd.min_radius: must be below max_radius");
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

std::vector<TrackerSetting> tracker_settings(const TrackerConfig& t) {
  std::vector<TrackerSetting> out;
  std::string filters = "[";
  for (int i = 0; i < t.model_count; ++i) filters += (i == 0 ? "" : ", ") + std::string(motion_model_name(t.models[i]));
  out.push_back(text_setting("tracker.filters", filters + "]"));
  out.push_back(number_setting("tracker.camera_mask", t.camera_mask, true));
  out.push_back(number_setting("tracker.tracking_confirmation", t.tracking_confirmation, false));
  out.push_back(number_setting("tracker.degraded_confirmation", t.degraded_confirmation, false));
  out.push_back(number_setting("tracker.max_weak_seconds", t.max_weak_seconds, false));
  out.push_back(text_setting("tracker.weak_valid_at_start", t.weak_valid_at_start ? "true" : "false"));
  out.push_back(number_setting("tracker.min_hand_view_angle", t.min_hand_view_angle, false));
  out.push_back(number_setting("tracker.coast_frames", t.coast_frames, true));
  out.push_back(text_setting("tracker.reinitialisation",
                             t.reinitialisation == Reinitialisation::kLastGood ? "last_good" : "coarse_pose"));
  out.push_back(number_setting("tracker.nominal_fps", 1.0 / t.nominal_frame_interval, false));
  out.push_back(text_setting("tracker.prior_sigma", phi_text(t.prior_sigma)));
  out.push_back(number_setting("tracker.prior_fps", t.prior_frame_interval > 0 ? 1.0 / t.prior_frame_interval : 0,
                               false));
  out.push_back(text_setting("tracker.initial_sigma", phi_text(t.initial_sigma)));
  out.push_back(text_setting("tracker.moccd.hand_outline", hand_outline_name(t.moccd.hand_outline)));
  for (const IntParam& p : kMoccdInts)
    out.push_back(number_setting(std::string("tracker.moccd.") + p.name, t.moccd.*p.member, true));
  for (const RealParam& p : kMoccdReals)
    out.push_back(number_setting(std::string("tracker.moccd.") + p.name, t.moccd.*p.member, false));
  return out;
}

}  // namespace moccd
