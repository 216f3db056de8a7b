// A method that tracks the limb frame by frame: the MOCCD tracker, and the reference methods of
// the paper's comparison (a particle filter, 3D active contours). The evaluation runs any of them
// through the same loop and scores them the same way.
#pragma once

#include <cstdint>
#include <string>

#include "moccd/image.hpp"
#include "moccd/limb_model.hpp"
#include "moccd/rig.hpp"
#include "moccd/status.hpp"
#include "moccd/track_output.hpp"
#include "moccd/types.hpp"

namespace moccd {

class TrackingMethod {
 public:
  virtual ~TrackingMethod() = default;

  // Init: the rig, the person's lengths, the coarse initial pose and which cameras to use (bit c:
  // camera c), as the paper's initialisation gives them. May allocate.
  virtual Status init(const Rig& rig, const PersonDimensions& person, const Phi& initial_pose,
                      std::uint8_t camera_mask, std::string& error) = 0;

  // One frame; images[c] invalid when camera c delivered nothing. Fills out.phi and out.points
  // whenever it has an estimate, and says whether the pose is valid.
  virtual Status step(std::uint64_t frame_index, std::uint64_t timestamp_ns,
                      const ImageView images[], TrackOutput& out) = 0;

  virtual const char* name() const = 0;
};

}  // namespace moccd
