// Images for a person to see where and why a track fails: each camera's image with the fitted
// contour (the LimbContour samples of the estimate: green while the pose is valid, red when lost),
// the estimated points as crosses and the ground truth p1, p2, p3 as yellow circles.
#pragma once

#include <string>

#include "moccd/contour.hpp"
#include "moccd/image.hpp"
#include "moccd/rig.hpp"
#include "moccd/track_output.hpp"

namespace moccd {
namespace eval {

class OverlayWriter {
 public:
  // Writes into dir/<sequence_name>/cam<c>_<frame>.png; draws the estimate with the hand's outline
  // the tracker fits.
  OverlayWriter(const std::string& dir, const std::string& sequence_name, const Rig& rig,
                const PersonDimensions& person, HandOutline outline);

  // false with a reason when the folder cannot be made or the contour not configured.
  bool ready(std::string& error) const;

  // One image per enabled camera that delivered one. truth may be nullptr.
  bool write(int frame, const ImageView images[], unsigned camera_mask, const TrackOutput& out,
             const LimbPoints* truth, std::string& error);
  int cameras_written() const { return written_; }

  const std::string& folder() const { return folder_; }

 private:
  std::string folder_;
  std::string name_;
  const Rig& rig_;
  LimbContour contour_;
  std::string error_;
  int written_ = 0;
};

}  // namespace eval
}  // namespace moccd
