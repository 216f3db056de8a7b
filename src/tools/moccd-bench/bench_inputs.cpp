#include "bench_inputs.hpp"

#include <memory>

#include "file/file_capture.hpp"

namespace moccd {
namespace bench {
namespace {

Inputs* g_inputs = nullptr;

bool copy_frames(const std::string& dir, int max_frames, Inputs& out, std::string& error) {
  hal::FileCaptureConfig config;
  config.sequence_dir = dir;
  // Large (a frame pool); on the heap, at load time only.
  auto capture = std::make_unique<hal::FileCapture>(config);
  if (!ok(capture->init_status()) || !ok(capture->start())) {
    error = dir + ": " + capture->last_error().c_str();
    return false;
  }
  out.info = capture->sequence();
  out.rig = capture->rig();
  while (static_cast<int>(out.frames.size()) < max_frames) {
    const hal::FrameSet* set = nullptr;
    const Status got = capture->acquire(&set, 1000);
    if (got == Status::kEndOfStream) break;
    if (!ok(got)) {
      error = dir + ": " + capture->last_error().c_str();
      return false;
    }
    Frame frame;
    frame.index = set->frame_index;
    frame.timestamp_ns = set->timestamp_ns;
    for (int c = 0; c < set->camera_count && c < capacity::kMaxCameras; ++c) {
      const hal::CameraFrame& cam = set->cameras[c];
      if (!cam.present) {
        error = dir + ": frame " + std::to_string(set->frame_index) + " lacks camera " +
                std::to_string(c) + " (" + capture->last_error().c_str() + ")";
        capture->release(set);
        return false;
      }
      const ImageView& v = cam.image;
      frame.images[c] = ImageView{nullptr, v.width, v.height, v.width, v.max_value};
      frame.pixels[c].resize(static_cast<std::size_t>(v.width) * static_cast<std::size_t>(v.height));
      for (int y = 0; y < v.height; ++y) {
        for (int x = 0; x < v.width; ++x) {
          frame.pixels[c][static_cast<std::size_t>(y) * static_cast<std::size_t>(v.width) +
                          static_cast<std::size_t>(x)] = v.at(x, y);
        }
      }
    }
    out.frames.push_back(std::move(frame));
    capture->release(set);
  }
  capture->stop();
  // Views last: the vectors moved while the list grew.
  for (Frame& frame : out.frames) {
    for (int c = 0; c < out.rig.camera_count; ++c) frame.images[c].pixels = frame.pixels[c].data();
  }
  if (out.frames.size() < 2) {
    error = dir + ": fewer than two frame sets";
    return false;
  }
  return true;
}

// Runs the default three-filter tracker over the frames and keeps every instance's start.
bool record_fits(Inputs& out, std::string& error) {
  const TrackerConfig config = tracker_config(3);
  auto tracker = std::make_unique<Tracker>();
  Message message;
  if (!ok(tracker->init(config, out.rig, out.info.person, out.info.init, message))) {
    error = std::string("tracker init: ") + message.c_str();
    return false;
  }
  const PhiCov prior_cov = config.prior_sigma.cwiseProduct(config.prior_sigma).asDiagonal();
  auto check = std::make_unique<Moccd>();
  if (!ok(check->configure(config.moccd, out.info.person, message))) {
    error = std::string("moccd configure: ") + message.c_str();
    return false;
  }
  for (std::size_t f = 0; f < out.frames.size(); ++f) {
    const Frame& frame = out.frames[f];
    tracker->predict(frame.timestamp_ns);
    for (int i = 0; i < tracker->instance_count(); ++i) {
      if (f > 0) {
        FitInput input{static_cast<int>(f), i, tracker->start_of(i), prior_cov};
        if (check->fit(out.rig, frame.images, input.prior_mean, input.prior_cov).usable()) {
          out.fits.push_back(input);
        }
      }
      tracker->measure(i, frame.images);
    }
    TrackOutput track;
    tracker->conclude(frame.index, frame.timestamp_ns, frame.images, track);
  }
  if (out.fits.empty()) {
    error = "no usable fit on any frame: the sequence does not suit the MOCCD benchmarks";
    return false;
  }
  return true;
}

}  // namespace

bool load_inputs(const std::string& dir, int max_frames, Inputs& out, std::string& error) {
  out.sequence_dir = dir;
  return copy_frames(dir, max_frames, out, error) && record_fits(out, error);
}

const Inputs& inputs() { return *g_inputs; }
void set_inputs(Inputs* in) { g_inputs = in; }

TrackerConfig tracker_config(int filters) {
  TrackerConfig config;
  static const MotionModel kVariants[3][3] = {
      {MotionModel::kConstantVelocity},
      {MotionModel::kConstantAcceleration, MotionModel::kConstantVelocity},
      {MotionModel::kConstantAcceleration, MotionModel::kConstantVelocity,
       MotionModel::kConstantPosition}};
  config.model_count = filters;
  for (int i = 0; i < filters; ++i) config.models[i] = kVariants[filters - 1][i];
  return config;
}

void first_cameras(const Frame& frame, int cameras, ImageView out[]) {
  for (int c = 0; c < capacity::kMaxCameras; ++c) out[c] = c < cameras ? frame.images[c] : ImageView{};
}

}  // namespace bench
}  // namespace moccd
