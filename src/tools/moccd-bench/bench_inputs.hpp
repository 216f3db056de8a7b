// The inputs of every sequence benchmark: the frames of one rendered sequence, read once through
// the file HAL into memory (so disk and decoding stay out of the timed loops, except in the HAL's
// own benchmark), and the priors a running three-filter tracker gives its MOCCD instances on those
// frames (so a fit starts where it would in the tracking loop).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "moccd/capacity.hpp"
#include "moccd/image.hpp"
#include "moccd/io/sequence.hpp"
#include "moccd/moccd.hpp"
#include "moccd/rig.hpp"
#include "moccd/tracker.hpp"

namespace moccd {
namespace bench {

// One frame set held in memory.
struct Frame {
  std::uint64_t index = 0;
  std::uint64_t timestamp_ns = 0;
  std::vector<std::uint16_t> pixels[capacity::kMaxCameras];
  ImageView images[capacity::kMaxCameras];
};

// A start of one MOCCD instance recorded from the tracking loop: frame, prior mean, prior covariance.
struct FitInput {
  int frame = 0;
  int instance = 0;
  Phi prior_mean = Phi::Zero();
  PhiCov prior_cov = PhiCov::Zero();
};

struct Inputs {
  std::string sequence_dir;
  SequenceInfo info;
  Rig rig;
  std::vector<Frame> frames;
  // Starts of every instance in every frame after the first (the first starts from the coarse
  // initial pose with the wider initial covariance), where the default fit is usable.
  std::vector<FitInput> fits;
};

// Reads at most max_frames frame sets of the sequence in `dir` and records the fit inputs.
// Returns false with a message naming the file or the reason.
bool load_inputs(const std::string& dir, int max_frames, Inputs& out, std::string& error);

// The inputs loaded by main() from --sequence=DIR.
const Inputs& inputs();
void set_inputs(Inputs* inputs);

// The default configuration with the bank {ca, cv, cp} cut to its first `filters` entries, in the
// paper's variants: 1 = {cv}, 2 = {ca, cv}, 3 = {ca, cv, cp}.
TrackerConfig tracker_config(int filters);

// The images of a frame with only the first `cameras` cameras present (the others invalid views,
// which every method leaves out).
void first_cameras(const Frame& frame, int cameras, ImageView out[]);

}  // namespace bench
}  // namespace moccd
