// One sequence of the evaluation: read and checked up front (so that a bad path fails before any
// work), then replayed through the file HAL into the method, every frame scored.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "moccd/eval/scoring.hpp"
#include "moccd/io/sequence.hpp"
#include "moccd/rig.hpp"
#include "moccd/track_output.hpp"
#include "options.hpp"

namespace moccd {
namespace eval {

struct SequenceJob {
  std::string dir;  // without a trailing '/'
  SequenceInfo info;
  Rig rig;
  GroundTruth truth;
  std::uint8_t camera_mask = 0;  // cameras the method uses (and the HAL reads)
};

// One frame of --trace: what the method said and how far it was from the truth.
struct FrameTrace {
  int frame = 0;
  TrackOutput out;
  bool has_truth = false;
  double error_m[kPointCount] = {0, 0, 0};
};

// One instance of the MOCCD bank in one frame of --bank-trace: its start (the filter's prediction,
// or the pose at a (re)initialisation) and its fit, each as the error of p1, p2, p3 against the
// truth, so that a wrong frame can be pinned on a bad prediction or on a bad fit.
struct BankTrace {
  int frame = 0;
  int instance = 0;
  MotionModel model = MotionModel::kConstantPosition;
  bool won = false;
  bool usable = false;
  bool has_truth = false;
  double start_error_m[kPointCount] = {0, 0, 0};
  double fit_error_m[kPointCount] = {0, 0, 0};
  double confirmation = 0;
  double separation = 0;
  double distance = 0;  // Mahalanobis distance of the fit from its start under the tracker's prior_sigma
  int iterations = 0;
};

struct SequenceRun {
  SequenceScore score;
  std::vector<double> step_ms;  // time of method.step() per frame
  int missing_images = 0;       // images the HAL could not deliver
  std::string first_missing;    // its reason, naming the file
  // Images the daemon's camera screen left out (hal/camera_screen.hpp): stamped apart from the
  // other cameras, repeating the camera's previous image, without spatial structure.
  int skewed_images = 0;
  int frozen_images = 0;
  int unstructured_images = 0;
  int overlays_written = 0;
  std::vector<FrameTrace> trace;  // filled with --trace only
  std::vector<BankTrace> bank;    // filled with --bank-trace only
  std::string error;  // non-empty: the sequence could not be run to its end
};

// Reads sequence.yaml, rig.yaml and groundtruth.csv and checks the cameras asked for.
bool prepare_sequence(const std::string& dir, const EvalOptions& options, SequenceJob& job,
                      std::string& error);

// The --trace CSV of all runs, in sequence order.
std::string trace_csv(const std::vector<SequenceRun>& runs);

// The --bank-trace CSV of all runs, in sequence order.
std::string bank_trace_csv(const std::vector<SequenceRun>& runs);

// Every frame set passes the daemon's camera screen with its defaults (the skew tolerance half the
// sequence's frame interval) before the method sees it, so the figures are the daemon's.
// frames_done is advanced after every frame, for the progress display.
SequenceRun run_sequence(const SequenceJob& job, const EvalOptions& options,
                         std::atomic<long>& frames_done);

}  // namespace eval
}  // namespace moccd
