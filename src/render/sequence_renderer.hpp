// Renders one sequence into a folder of the shared format (docs: dataset-format.md): rig.yaml,
// sequence.yaml (with a coarse initialisation, never the truth), groundtruth.csv, timestamps.csv,
// camN/NNNNNN.pgm, optionally labels/camN/NNNNNN.pgm (part labels of each pixel), and last a
// completion marker. Deterministic: the same spec gives the same bytes, whatever the thread count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "moccd/status.hpp"
#include "moccd/types.hpp"
#include "render/actor.hpp"
#include "render/motion.hpp"

namespace moccd {
namespace render {

// Written last into a finished sequence folder.
inline constexpr const char* kCompleteMarker = "COMPLETE";

// At this speed the written motions' shortest strokes (0.7 s) last about a frame and a half at
// 15 fps; faster is no motion a tracker could follow.
inline constexpr double kMaxMotionSpeed = 8.0;

struct SequenceSpec {
  std::string name = "custom";
  HandConfiguration configuration = HandConfiguration::kFist;
  MotionKind motion = MotionKind::kScrew;
  int person = 0;              // 0..3, see persons.hpp
  double distance = 1.2;       // mean distance of the limb from the rig, metres
  int frames = 120;
  double fps = 15;
  // The motion plays this many times as fast as written (motion.cpp), the frame rate unchanged:
  // a person's quick reach is the case the prior and the filters are sized for, and the written
  // motions are gentle (docs/moccd.md). Scene events (a pole, leaving the view) keep the clock.
  double motion_speed = 1.0;
  std::uint64_t seed = 1;
  std::string rig = "digiclops";
  double resolution_scale = 1.0;  // 1: VGA; smaller for quick tests (see make_rig)
  int motion_blur = 1;         // time samples within the exposure (1: no motion blur)
  double exposure_time = 0.012;  // seconds, for motion blur
  int max_value = 255;         // 255: 8-bit PGM; up to 65535: 16-bit PGM
  bool labels = false;         // also write label masks
  int threads = 2;
  std::string photo_dir;       // empty: default_photo_dir()
  bool occluder = false;       // a pole crosses the view in front of the limb (occluder.hpp)
  bool leave_view = false;     // the person moves out of the view and back (leave_view_offset)
};

// Nominal phi of a pose: angles from the points, radii from the actor (see Actor::radius_*).
Phi phi_of(const LimbPoints& points, double r1, double r4);

// The coarse initialisation a person would give for `truth`: p1 moved 2-4 cm in a random
// direction, each angle 2-5 degrees off, the radii 5-12 % off.
Phi coarse_init(const Phi& truth, std::uint64_t seed);

// Called from the rendering threads' coordinator with (images done, images total).
using Progress = std::function<void(int, int)>;

Status render_sequence(const SequenceSpec& spec, const std::string& dir, const Progress& progress,
                       std::string& error);

}  // namespace render
}  // namespace moccd
