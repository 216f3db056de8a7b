// The MOCCD tracker (Tracker) as a TrackingMethod, for the evaluation.
#pragma once

#include <memory>

#include "moccd/tracker.hpp"
#include "moccd/tracking_method.hpp"

namespace moccd {

class MoccdMethod : public TrackingMethod {
 public:
  explicit MoccdMethod(const TrackerConfig& config) : config_(config) {}

  Status init(const Rig& rig, const PersonDimensions& person, const Phi& initial_pose,
              std::uint8_t camera_mask, std::string& error) override {
    config_.camera_mask = camera_mask;
    tracker_ = std::make_unique<Tracker>();  // large: keep it off the stack
    Message message;
    const Status status = tracker_->init(config_, rig, person, initial_pose, message);
    if (!ok(status)) error = message.c_str();
    return status;
  }

  Status step(std::uint64_t frame_index, std::uint64_t timestamp_ns, const ImageView images[],
              TrackOutput& out) override {
    return tracker_->step(frame_index, timestamp_ns, images, out);
  }

  const char* name() const override { return "moccd"; }
  const Tracker& tracker() const { return *tracker_; }

 private:
  TrackerConfig config_;
  std::unique_ptr<Tracker> tracker_;
};

}  // namespace moccd
