#include "replay_fixture.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "file/file_capture.hpp"
#include "moccd/hal/camera_screen.hpp"
#include "moccd/io/rig_io.hpp"
#include "moccd/io/sequence.hpp"
#include "silhouette_sequences.hpp"

namespace moccd {
namespace test {
namespace {

void write_pgm(const std::string& path, const ImageView& image) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  std::fprintf(f, "P5\n%d %d\n255\n", image.width, image.height);
  std::vector<unsigned char> row(static_cast<std::size_t>(image.width));
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) row[static_cast<std::size_t>(x)] = static_cast<unsigned char>(image.at(x, y));
    std::fwrite(row.data(), 1, row.size(), f);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

// The folder, made before main() so that no test's leak check sees its allocations.
class ReplayFolder {
 public:
  ReplayFolder() {
    char pattern[] = "/tmp/moccd_replay_XXXXXX";
    if (::mkdtemp(pattern) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir_ = pattern;
    const Rig rig = make_test_rig(3);
    std::string error;
    if (!ok(save_rig(dir_ + "/rig.yaml", rig, error))) throw std::runtime_error(error);
    SequenceInfo info;
    info.name = "reliability_screw";
    info.frames = kReplayFrames;
    info.fps = kReplayFps;
    info.person = test_person();
    info.init = replay_init();
    info.motion = "screw";
    if (!ok(save_sequence_info(dir_, info, error))) throw std::runtime_error(error);
    for (int c = 0; c < rig.camera_count; ++c) std::filesystem::create_directories(dir_ + "/cam" + std::to_string(c));
    for (int f = 0; f < kReplayFrames; ++f) {
      ViewStyle style;
      style.seed = 100 + static_cast<std::uint32_t>(f);
      SyntheticViews views;
      render_silhouettes(rig, info.person, replay_truth(f), style, views);
      for (int c = 0; c < rig.camera_count; ++c) {
        char name[64];
        std::snprintf(name, sizeof name, "/cam%d/%06d.pgm", c, f);
        write_pgm(dir_ + name, views.views[c]);
      }
    }
    // Read it back once: yaml-cpp builds tables on first use and keeps them, which the leak check
    // of the first test would otherwise report.
    Rig read_rig;
    if (!ok(load_sequence(dir_, info, read_rig, error))) throw std::runtime_error(error);
  }
  ~ReplayFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
};

const ReplayFolder& folder() {
  static const ReplayFolder instance;
  return instance;
}
const bool kFolderMadeBeforeTests = !folder().dir().empty();

}  // namespace

Phi replay_truth(int frame) { return screw_pose(frame); }

Phi replay_init() { return coarse_start(replay_truth(0)); }

bool light_tracker() { return std::getenv("MOCCD_RELIABILITY_LIGHT") != nullptr; }

TrackerConfig replay_config() {
  TrackerConfig config;
  if (light_tracker()) {
    config.moccd.samples_per_camera = 16;
    config.moccd.max_iterations = 6;
  }
  return config;
}

const std::string& replay_dir() {
  (void)kFolderMadeBeforeTests;
  return folder().dir();
}

hal::CameraScreenConfig replay_screen_config() {
  hal::CameraScreenConfig config;
  if (std::getenv("MOCCD_RELIABILITY_NO_FREEZE_DETECTOR") != nullptr) config.detect_frozen = false;
  if (std::getenv("MOCCD_RELIABILITY_NO_STRUCTURE_CHECK") != nullptr) config.min_tile_correlation = 0;
  // A tolerance beyond any timestamp: every present camera is kept.
  if (std::getenv("MOCCD_RELIABILITY_NO_SKEW_CHECK") != nullptr) config.max_skew_ns = UINT64_MAX;
  return config;
}

std::uint64_t replay_max_skew_ns() {
  hal::FileCaptureConfig config;
  config.sequence_dir = replay_dir();
  const hal::FileCapture capture(config);
  return hal::CameraScreen(replay_screen_config(), capture).config().max_skew_ns;
}

void run_replay(const hal::FaultPlan& faults, const TrackerConfig& config, ReplayRun& run,
                const hal::CameraScreenConfig& screen_config) {
  run = ReplayRun{};
  hal::FileCaptureConfig capture_config;
  capture_config.sequence_dir = replay_dir();
  capture_config.faults = faults;
  hal::FileCapture capture(capture_config);
  run.start = capture.init_status();
  if (!ok(run.start)) return;
  hal::CameraScreen screen(screen_config, capture);  // as the daemon's pipeline: its pairing
  Tracker tracker;
  Message error;
  run.start = tracker.init(config, capture.rig(), capture.sequence().person, capture.sequence().init, error);
  if (!ok(run.start)) return;
  run.start = capture.start();
  if (!ok(run.start)) return;
  hal::ScreenedSet screened;
  for (;;) {
    const hal::FrameSet* set = nullptr;
    const Status s = capture.acquire(&set, 1000);
    if (s == Status::kEndOfStream || !ok(s) || run.frames >= kReplayFrames) {
      if (set != nullptr) capture.release(set);
      break;
    }
    // As the daemon's pipeline: a camera that is not present gives an invalid view, and the
    // camera screen leaves out the cameras exposed apart, frozen or without structure.
    FrameRecord& r = run.records[run.frames++];
    screen.screen(*set, screened);
    r.present = screened.kept;
    r.frozen = screened.frozen;
    r.skewed = screened.skewed;
    r.unstructured = screened.unstructured;
    const ImageView* images = screened.images;
    TrackOutput out;
    tracker.step(set->frame_index, screened.timestamp_ns, images, out);
    r.frame_index = set->frame_index;
    r.timestamp_ns = set->timestamp_ns;
    r.skew_ns = set->skew_ns;
    r.state = out.state;
    r.pose_valid = out.pose_valid;
    r.camera_mask = out.camera_mask;
    r.cameras_used = out.cameras_used;
    r.phi = out.phi;
    r.error = point_errors(out.phi, replay_truth(static_cast<int>(set->frame_index)), test_person()).max();
    capture.release(set);
  }
  capture.stop();
}

}  // namespace test
}  // namespace moccd
