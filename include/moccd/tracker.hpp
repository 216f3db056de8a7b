// The tracking loop of paper section 4.2: N MOCCD instances, each started from the prediction of
// its own Kalman filter (constant position, velocity or acceleration), the best measurement chosen
// by Winner-Takes-All, and every filter updated with it. Around it, the firmware's honesty about
// loss: a state per frame, no valid pose without an acceptable fit, and re-initialisation.
//
// step() runs the three phases in order. A caller with threads may instead call predict(), then
// measure(i) for every instance in parallel (each instance owns all its storage), then conclude().
// Nothing allocates after init().
#pragma once

#include <cstdint>

#include "moccd/capacity.hpp"
#include "moccd/kinematic_filter.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/moccd.hpp"
#include "moccd/rig.hpp"
#include "moccd/status.hpp"
#include "moccd/track_output.hpp"
#include "moccd/winner_takes_all.hpp"

namespace moccd {

enum class Reinitialisation : std::uint8_t {
  kCoarsePose,  // restart from the configured coarse initial pose (the person stands where told)
  kLastGood,    // restart from the last acceptable fit, the pose the filters last followed
                // (the person moved out and back); it may be a weak fit past max_weak_seconds
};

struct TrackerConfig {
  // The bank, in order. The paper's variants: {cv}; {ca, cv}; {ca, cv, cp}.
  MotionModel models[capacity::kMaxFilters] = {MotionModel::kConstantAcceleration,
                                               MotionModel::kConstantVelocity,
                                               MotionModel::kConstantPosition};
  int model_count = 3;

  MoccdParams moccd;
  KinematicNoise noise;
  WtaParameters wta;

  // The prior covariance of every MOCCD around its filter's prediction (paper: "assumed to be a
  // constant matrix"; here constant at a given frame rate, below). Its spread is how far the limb
  // may lie from a prediction, not how far it moves in a frame: the velocity model's error one
  // frame ahead at the slowest frame rate (kinematic_defaults::kPredictionSpread: 1.8 cm,
  // 0.053 rad, 6 mm). A spread of a whole frame's motion (3 cm and 0.12 rad, the value before)
  // lets the fits slide where the images do not hold them: on the rendered suites it left 1.5 to
  // 2.4 times the frames tracking while more than 12 cm off (331 / 66 / 121 against 220 / 27 / 71;
  // docs/moccd.md, "The MOCCD's prior").
  Phi prior_sigma = per_parameter(kinematic_defaults::kPredictionSpread);
  // The frame interval prior_sigma holds at. A prediction dt ahead is off by a dt^2 / 2, so at a
  // shorter interval the position and angle parts narrow with (dt / prior_frame_interval)^2, frame
  // by frame from the timestamps (the radii do not move with the limb). They never widen past
  // prior_sigma: a wider prior was measured to let the fits slide (docs/moccd.md), so after a
  // dropped frame the bank relies on coasting instead. On the ranking suite rendered at 30 fps the
  // narrowed prior keeps 86.7 % of the pairs against 79.6 % with the 15 fps one and 465 frames valid
  // while wrong against 804 (docs/moccd.md, "The prior at 30 frames per second"); at 15 fps nothing
  // changes but the timestamps' jitter. 0: the prior stays prior_sigma, constant as in the paper.
  Real prior_frame_interval = kinematic_defaults::kSlowestFrameInterval;

  // Uncertainty of the initial pose and of a re-initialisation: a coarse pose is off by a few cm
  // and degrees (the sequence format's `init`), so the first fit gets a wider window.
  Phi initial_sigma = (Phi() << 0.05, 0.05, 0.05, 0.2, 0.2, 0.2, 0.2, 0.008, 0.008).finished();

  // A frame is confirmed when the winner's confirmation measurement reaches tracking_confirmation
  // and every enabled camera took part: state tracking. A usable fit above degraded_confirmation
  // (or one with a camera missing) is degraded: the pose is still valid. Anything below is a bad
  // frame: the state is lost at once and no pose is valid.
  Real tracking_confirmation = 0.6;
  Real degraded_confirmation = 0.4;

  // A weak fit (confirmation below tracking_confirmation) keeps the pose valid only this long after
  // the last strong one (seconds of frame time). Weak evidence may carry a track through a short
  // partial occlusion or blur, but it does not hold the limb where the images say little (in depth
  // above all): the rendered suites' fits that slid away did so through long runs of weak frames
  // (docs/moccd.md). Half a second bridges several frames at any rate a head runs (7 at 15 fps).
  // Past it the state is lost and no pose valid, while the filters go on following the fits, so
  // the first strong fit resumes the track. 0: every weak fit is lost.
  Real max_weak_seconds = 0.5;
  // Whether the weak fits of the first max_weak_seconds after init are valid, the coarse initial
  // pose standing in for a strong fit. Off: the coarse pose is a guess made before any image (the
  // head may start with nobody in view), so nothing vouches for a weak fit until a strong one.
  // A VM run reported valid poses on a camera test pattern that way (weak fits, 0.42 and 0.50).
  bool weak_valid_at_start = false;

  // A fit whose hand lies within this angle (radians) of the line of sight to the wrist of every
  // camera that delivered an image is never valid, whatever its confirmation (state lost; the
  // filters follow it as they follow a weak fit). Seen so nearly end-on, the hand projects at
  // most sin(angle) of its length, at 20 degrees a third: for a 10 to 21 cm hand 3.5 to 7 cm,
  // shorter than the 8 cm a palm is broad, so its outline is a blob with no direction, and nothing
  // in the images says where along the line of sight the fingertip lies. It is also where the fits
  // end when they shorten a hand they cannot follow (docs/moccd.md, "A hand seen end-on").
  // 0: off.
  Real min_hand_view_angle = 0.349;  // 20 degrees

  // While lost the filters coast on their predictions for coast_frames frames, then the bank is
  // re-initialised from `reinitialisation` every frame until a fit is acceptable again.
  int coast_frames = 2;
  Reinitialisation reinitialisation = Reinitialisation::kLastGood;

  // Cameras of the rig the tracker uses (bit c: camera c). A disabled camera's images are ignored
  // and its absence does not degrade the state; the paper's two-camera experiment disables one.
  std::uint8_t camera_mask = 0xFF;

  // Frame interval used when timestamps are missing, equal or out of order (seconds).
  Real nominal_frame_interval = 1.0 / 25.0;
};

// The prior's standard deviations for a prediction dt ahead (TrackerConfig::prior_frame_interval).
Phi prior_sigma_at(const Phi& prior_sigma, Real prior_frame_interval, Real dt);

class Tracker {
 public:
  // Init only. The rig, the person's lengths and the coarse initial pose are all the tracker is
  // given (paper: "only a coarse initialisation of the model parameters is required").
  Status init(const TrackerConfig& config, const Rig& rig, const PersonDimensions& person,
              const Phi& initial_pose, Message& error);

  // One frame: images[c] of camera c (an invalid view when the camera delivered nothing).
  Status step(std::uint64_t frame_index, std::uint64_t timestamp_ns, const ImageView images[],
              TrackOutput& out);

  // The three phases of step(), for running the instances in parallel.
  void predict(std::uint64_t timestamp_ns);
  void measure(int instance, const ImageView images[]);
  Status conclude(std::uint64_t frame_index, std::uint64_t timestamp_ns, const ImageView images[],
                  TrackOutput& out);

  int instance_count() const { return config_.model_count; }
  const Moccd& instance(int i) const { return moccd_[i]; }
  const KinematicFilter& filter(int i) const { return filters_[i]; }
  const Phi& start_of(int i) const { return start_[i]; }
  const PhiCov& start_cov_of(int i) const { return start_cov_[i]; }
  const TrackerConfig& config() const { return config_; }
  const Rig& rig() const { return rig_; }
  const PersonDimensions& person() const { return person_; }

  // Bytes of working memory the tracker holds (all of it inline in this object).
  static std::size_t working_memory_bytes() { return sizeof(Tracker); }

 private:
  void reinitialise(const Phi& pose);
  void enabled_only(const ImageView images[], ImageView enabled[]) const;

  TrackerConfig config_;
  Rig rig_;
  PersonDimensions person_{};
  Phi initial_pose_ = Phi::Zero();
  PhiCov initial_cov_ = PhiCov::Zero();
  int enabled_cameras_ = 0;

  Moccd moccd_[capacity::kMaxFilters];
  KinematicFilter filters_[capacity::kMaxFilters];
  Phi start_[capacity::kMaxFilters];  // where each MOCCD starts this frame
  PhiCov start_cov_[capacity::kMaxFilters];

  Phi last_good_ = Phi::Zero();  // the last acceptable fit (see Reinitialisation::kLastGood)
  bool have_last_good_ = false;
  bool fresh_start_ = true;  // the filters were just (re)initialised: predict nothing this frame
  std::uint64_t last_timestamp_ns_ = 0;
  bool have_timestamp_ = false;
  std::uint32_t bad_frames_ = 0;
  Real frame_interval_ = 0;  // of this frame, from predict()
  Real weak_seconds_ = 0;    // frame time since the last strong fit (init counts as one only
                             // with weak_valid_at_start), while the fits are weak
  Real min_hand_view_sine_ = 0;  // sin(config_.min_hand_view_angle), once at init
};

}  // namespace moccd
