// Reading and checking moccd-trackd's YAML configuration (init only: this file allocates freely).
// Every key is known: an unknown or misspelt key is an error, not silently ignored.
#include "daemon/daemon_config.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "moccd/io/config_reader.hpp"
#include "moccd/io/tracker_config_io.hpp"

namespace moccd {
namespace daemon {
namespace {

// A backend's pairing tolerance, set where the cameras share a trigger (their timestamps then lie
// far closer than half a frame interval, the default); the camera screen's default follows it.
std::uint64_t read_pairing_tolerance_ns(ConfigReader& r, const YAML::Node& backend, const std::string& name) {
  const double ms = r.real(backend["pairing_tolerance_ms"], name + ".pairing_tolerance_ms", 0.01, 10000);
  return static_cast<std::uint64_t>(ms * 1e6);
}

void read_faults(ConfigReader& r, const YAML::Node& list, hal::FaultPlan& plan) {
  struct Kind {
    const char* name;
    hal::FaultKind kind;
  };
  static const Kind kKinds[] = {
      {"drop", hal::FaultKind::kDrop},           {"missing", hal::FaultKind::kMissing},
      {"black", hal::FaultKind::kBlack},         {"saturated", hal::FaultKind::kSaturated},
      {"noise", hal::FaultKind::kNoise},         {"stripes", hal::FaultKind::kStripes},
      {"freeze", hal::FaultKind::kFreeze},       {"timestamp_offset", hal::FaultKind::kTimestampOffset},
      {"delay", hal::FaultKind::kDelay},
  };
  if (!list.IsSequence()) r.fail("file.faults", "must be a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "file.faults[" + std::to_string(i) + "]";
    const YAML::Node e = list[i];
    r.known_keys(e, where, {"kind", "camera", "first_frame", "last_frame", "probability", "value"});
    if (!e["kind"]) r.fail(where + ".kind", "is required");
    hal::FaultEvent event;
    const std::string kind = r.text(e["kind"], where + ".kind");
    bool known = false;
    for (const Kind& k : kKinds) {
      if (kind == k.name) {
        event.kind = k.kind;
        known = true;
      }
    }
    if (!known) r.fail(where + ".kind", "must be drop, missing, black, saturated, noise, stripes, freeze, timestamp_offset or delay");
    if (e["camera"]) event.camera = r.integer(e["camera"], where + ".camera", -1, capacity::kMaxCameras - 1);
    if (e["first_frame"]) event.first_frame = r.integer(e["first_frame"], where + ".first_frame", 0, 1L << 30);
    if (e["last_frame"]) event.last_frame = r.integer(e["last_frame"], where + ".last_frame", -1, 1L << 30);
    if (e["probability"]) event.probability = r.real(e["probability"], where + ".probability", 0, 1);
    if (e["value"]) event.value = r.integer(e["value"], where + ".value", -(1L << 30), 1L << 30);
    if (!plan.add(event)) r.fail(where, "too many fault events");
  }
}

void read_config(ConfigReader& r, const YAML::Node& root, DaemonConfig& c) {
  r.known_keys(root, "",
               {"version", "hal", "file", "v4l2", "libcamera", "rig", "rig_format", "opencv_board_view",
                "person", "initial_pose",
                "tracker", "output", "health"});
  if (!root["version"] || r.integer(root["version"], "version", 1, 1000) != 1)
    r.fail("version", "must be 1");
  if (const YAML::Node n = root["hal"]) {
    const std::string v = r.text(n, "hal");
    if (v == "file") c.hal = HalKind::kFile;
    else if (v == "v4l2") c.hal = HalKind::kV4l2;
    else if (v == "libcamera") c.hal = HalKind::kLibcamera;
    else r.fail("hal", "must be file, v4l2 or libcamera");
  }
  if (const YAML::Node f = root["file"]) {
    r.known_keys(f, "file", {"sequence", "playback", "loop", "fault_seed", "faults"});
    if (f["sequence"]) r.path(f["sequence"], "file.sequence", c.sequence_dir, sizeof c.sequence_dir);
    if (const YAML::Node p = f["playback"]) {
      const std::string v = r.text(p, "file.playback");
      if (v == "lockstep") c.pacing = Pacing::kLockstep;
      else if (v == "recorded_rate") c.pacing = Pacing::kRecordedRate;
      else if (v == "free_run") c.pacing = Pacing::kFreeRun;
      else r.fail("file.playback", "must be lockstep, recorded_rate or free_run");
    }
    if (f["loop"]) c.loop = r.boolean(f["loop"], "file.loop");
    if (f["fault_seed"]) c.faults.seed = static_cast<std::uint64_t>(r.integer(f["fault_seed"], "file.fault_seed", 0, 1L << 30));
    if (const YAML::Node list = f["faults"]) read_faults(r, list, c.faults);
  }
  if (const YAML::Node v = root["v4l2"]) {
    r.known_keys(v, "v4l2", {"devices", "width", "height", "fps", "pairing_tolerance_ms", "eof_offset_ms"});
    if (const YAML::Node d = v["devices"]) {
      if (!d.IsSequence() || d.size() < 1 || d.size() > static_cast<std::size_t>(capacity::kMaxCameras))
        r.fail("v4l2.devices", "must be a list of 1 to 3 device paths");
      c.v4l2.camera_count = static_cast<int>(d.size());
      for (std::size_t i = 0; i < d.size(); ++i)
        r.path(d[i], "v4l2.devices", c.v4l2.cameras[i].device, sizeof c.v4l2.cameras[i].device);
    }
    const int width = v["width"] ? r.integer(v["width"], "v4l2.width", 16, capacity::kMaxImageWidth) : 0;
    const int height = v["height"] ? r.integer(v["height"], "v4l2.height", 16, capacity::kMaxImageHeight) : 0;
    if ((width == 0) != (height == 0)) r.fail("v4l2.width", "width and height go together");
    for (auto& cam : c.v4l2.cameras) {
      cam.width = width;
      cam.height = height;
    }
    if (v["fps"]) {
      c.v4l2.interval_numerator = 1;
      c.v4l2.interval_denominator = static_cast<std::uint32_t>(r.integer(v["fps"], "v4l2.fps", 1, 240));
    }
    if (v["pairing_tolerance_ms"]) c.v4l2.tolerance_ns = read_pairing_tolerance_ns(r, v, "v4l2");
    if (v["eof_offset_ms"]) {
      const double ms = r.real(v["eof_offset_ms"], "v4l2.eof_offset_ms", 0, 10000);
      c.v4l2.eof_to_start_of_exposure_ns = static_cast<std::uint64_t>(ms * 1e6 + 0.5);
    }
  }
  if (const YAML::Node l = root["libcamera"]) {
    r.known_keys(l, "libcamera", {"cameras", "width", "height", "fps", "pairing_tolerance_ms"});
    const YAML::Node ids = l["cameras"];
    if (!ids || !ids.IsSequence() || ids.size() < 1 || ids.size() > static_cast<std::size_t>(capacity::kMaxCameras))
      r.fail("libcamera.cameras", "must be a list of 1 to 3 camera ids (any: the next camera libcamera lists)");
    c.libcamera.camera_count = static_cast<int>(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) {
      char* id = c.libcamera.camera_ids[i];
      r.path(ids[i], "libcamera.cameras", id, sizeof c.libcamera.camera_ids[i]);
      if (std::strcmp(id, "any") == 0) id[0] = '\0';
    }
    const int width = l["width"] ? r.integer(l["width"], "libcamera.width", 16, capacity::kMaxImageWidth) : 0;
    const int height = l["height"] ? r.integer(l["height"], "libcamera.height", 16, capacity::kMaxImageHeight) : 0;
    if ((width == 0) != (height == 0)) r.fail("libcamera.width", "width and height go together");
    c.libcamera.width = width;
    c.libcamera.height = height;
    if (l["fps"]) {
      c.libcamera.interval_numerator = 1;
      c.libcamera.interval_denominator = static_cast<std::uint32_t>(r.integer(l["fps"], "libcamera.fps", 1, 240));
    }
    if (l["pairing_tolerance_ms"]) c.libcamera.tolerance_ns = read_pairing_tolerance_ns(r, l, "libcamera");
    c.have_libcamera = true;
  }
  if (const YAML::Node f = root["rig_format"]) {
    const std::string v = r.text(f, "rig_format");
    if (v == "rig_yaml") c.rig_format = RigFormat::kRigYaml;
    else if (v == "opencv") c.rig_format = RigFormat::kOpenCv;
    else if (v == "kalibr") c.rig_format = RigFormat::kKalibr;
    else r.fail("rig_format", "must be rig_yaml, opencv or kalibr");
  }
  if (const YAML::Node rig = root["rig"]) {
    if (c.rig_format == RigFormat::kOpenCv) {
      if (!rig.IsSequence() || rig.size() < 1 || rig.size() > static_cast<std::size_t>(capacity::kMaxCameras))
        r.fail("rig", "with rig_format opencv: a list of 1 to 3 files, one per camera");
      c.opencv_file_count = static_cast<int>(rig.size());
      for (std::size_t i = 0; i < rig.size(); ++i)
        r.path(rig[i], "rig", c.opencv_files[i], sizeof c.opencv_files[i]);
      c.rig_file[0] = '\0';
      std::snprintf(c.rig_file, sizeof c.rig_file, "%s", c.opencv_files[0]);
    } else {
      r.path(rig, "rig", c.rig_file, sizeof c.rig_file);
    }
  }
  if (root["opencv_board_view"])
    c.opencv_board_view = r.integer(root["opencv_board_view"], "opencv_board_view", -1, 10000);
  if (const YAML::Node p = root["person"]) {
    r.known_keys(p, "person", {"forearm_length", "hand_length"});
    if (!p["forearm_length"] || !p["hand_length"])
      r.fail("person", "needs forearm_length and hand_length (metres)");
    c.person.forearm_length = r.real(p["forearm_length"], "person.forearm_length", 0.1, 0.6);
    c.person.hand_length = r.real(p["hand_length"], "person.hand_length", 0.05, 0.35);
    c.have_person = true;
  }
  if (root["initial_pose"]) {
    r.phi(root["initial_pose"], "initial_pose", c.initial_pose, -100, 100);
    if (c.initial_pose[kR1] <= 0 || c.initial_pose[kR4] <= 0)
      r.fail("initial_pose", "the radii r1, r4 (last two entries) must be positive");
    c.have_initial_pose = true;
  }
  if (root["tracker"]) read_tracker_section(r, root["tracker"], c.tracker, c.parallel_instances);
  if (const YAML::Node o = root["output"]) {
    r.known_keys(o, "output", {"destination", "key_file", "session_file"});
    if (o["destination"]) {
      r.path(o["destination"], "output.destination", c.destination, sizeof c.destination);
    }
    if (o["key_file"]) r.path(o["key_file"], "output.key_file", c.key_file, sizeof c.key_file);
    if (o["session_file"]) r.path(o["session_file"], "output.session_file", c.session_file, sizeof c.session_file);
  }
  if (const YAML::Node h = root["health"]) {
    r.known_keys(h, "health", {"stall_timeout_ms", "status_interval_ms", "camera_back_sets", "min_image_structure",
                                 "max_skew_ms"});
    if (h["stall_timeout_ms"]) c.stall_timeout_ms = r.integer(h["stall_timeout_ms"], "health.stall_timeout_ms", 20, 60000);
    if (h["status_interval_ms"])
      c.status_interval_ms = r.integer(h["status_interval_ms"], "health.status_interval_ms", 100, 60000);
    if (h["camera_back_sets"])
      c.camera_back_sets = r.integer(h["camera_back_sets"], "health.camera_back_sets", 1, 100000);
    if (h["min_image_structure"])
      c.screen.min_tile_correlation = r.real(h["min_image_structure"], "health.min_image_structure", 0, 0.95);
    if (h["max_skew_ms"])
      c.screen.max_skew_ns = static_cast<std::uint64_t>(r.real(h["max_skew_ms"], "health.max_skew_ms", 0.01, 10000) * 1e6);
  }
}

}  // namespace

const char* hal_kind_name(HalKind kind) {
  switch (kind) {
    case HalKind::kFile: return "file";
    case HalKind::kV4l2: return "v4l2";
    case HalKind::kLibcamera: return "libcamera";
  }
  return "unknown";
}

Status load_daemon_config(const char* path, DaemonConfig& config, Message& error) {
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    error.set("config %s: %s", path, std::strerror(errno));
    return errno == ENOENT ? Status::kMissing : Status::kIoError;
  }
  std::string text;
  char chunk[4096];
  ssize_t n;
  while ((n = ::read(fd, chunk, sizeof chunk)) > 0 && text.size() <= kMaxConfigFileBytes)
    text.append(chunk, static_cast<std::size_t>(n));
  ::close(fd);
  if (n < 0) {
    error.set("config %s: %s", path, std::strerror(errno));
    return Status::kIoError;
  }
  if (text.size() > kMaxConfigFileBytes) {
    error.set("config %s: larger than %zu bytes", path, kMaxConfigFileBytes);
    return Status::kFormatError;
  }
  ConfigReader reader(error);
  try {
    read_config(reader, YAML::Load(text), config);
  } catch (const ConfigError&) {
    return Status::kInvalidArgument;
  } catch (const YAML::Exception& e) {
    error.set("config %s: line %d: %s", path, e.mark.line + 1, e.msg.c_str());
    return Status::kFormatError;
  }
  return Status::kOk;
}

std::uint64_t configured_pairing_tolerance_ns(const DaemonConfig& c) {
  std::uint32_t numerator = 0, denominator = 0;
  std::uint64_t tolerance_ns = 0;
  switch (c.hal) {
    case HalKind::kFile: return 0;  // the sequence's rate: FileCapture::pairing_tolerance_ns
    case HalKind::kV4l2:
      numerator = c.v4l2.interval_numerator;
      denominator = c.v4l2.interval_denominator;
      tolerance_ns = c.v4l2.tolerance_ns;
      break;
    case HalKind::kLibcamera:
      numerator = c.libcamera.interval_numerator;
      denominator = c.libcamera.interval_denominator;
      tolerance_ns = c.libcamera.tolerance_ns;
      break;
  }
  if (tolerance_ns != 0) return tolerance_ns;
  if (numerator == 0 || denominator == 0) return 0;  // the device's own rate, known once started
  return hal::pairing_tolerance_for(0, static_cast<std::uint64_t>(numerator) * 1000000000ull / denominator);
}

Status check_max_skew(const DaemonConfig& c, std::uint64_t pairing_tolerance_ns, Message& error) {
  if (c.screen.max_skew_ns == 0 || c.screen.max_skew_ns >= pairing_tolerance_ns) return Status::kOk;
  error.set("config: health.max_skew_ms: %.3g ms is tighter than the capture's pairing tolerance of "
            "%.3g ms (half a frame interval): a camera that reconnects out of phase with the others "
            "would be paired but then left out of every set for good; leave max_skew_ms out to "
            "follow the pairing",
            static_cast<double>(c.screen.max_skew_ns) / 1e6, static_cast<double>(pairing_tolerance_ns) / 1e6);
  return Status::kInvalidArgument;
}

Status validate_daemon_config(const DaemonConfig& c, bool replay, Message& error) {
  if (c.key_file[0] == '\0') {
    error.set("config: output.key_file: the stream needs a key file (or --key FILE)");
    return Status::kInvalidArgument;
  }
  if (const Status s = check_tracker_config(c.tracker, error); !ok(s)) return s;
  if (replay) return Status::kOk;
  switch (c.hal) {
    case HalKind::kFile:
      if (c.sequence_dir[0] == '\0') {
        error.set("config: file.sequence: hal file needs a sequence folder");
        return Status::kInvalidArgument;
      }
      return Status::kOk;  // the sequence brings its own rig, person and initial pose
    case HalKind::kLibcamera:
#ifdef MOCCD_HAVE_LIBCAMERA
      if (!c.have_libcamera) {
        error.set("config: libcamera.cameras: hal libcamera needs the cameras");
        return Status::kInvalidArgument;
      }
      break;
#else
      error.set("config: hal: this build has no libcamera backend");
      return Status::kUnsupported;
#endif
    case HalKind::kV4l2:
      if (c.v4l2.cameras[0].device[0] == '\0') {
        error.set("config: v4l2.devices: hal v4l2 needs the camera devices");
        return Status::kInvalidArgument;
      }
      break;
  }
  if (const Status s = check_max_skew(c, configured_pairing_tolerance_ns(c), error); !ok(s)) return s;
  if (c.rig_file[0] == '\0') {
    error.set("config: rig: the sensor head needs its rig file");
    return Status::kInvalidArgument;
  }
  if (!c.have_person) {
    error.set("config: person: the sensor head needs forearm_length and hand_length");
    return Status::kInvalidArgument;
  }
  if (!c.have_initial_pose) {
    error.set("config: initial_pose: the sensor head needs a coarse initial pose");
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

}  // namespace daemon
}  // namespace moccd
