#include "overlay.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <system_error>

namespace moccd {
namespace eval {
namespace {

const cv::Scalar kValid(60, 200, 60);   // BGR
const cv::Scalar kLost(40, 40, 230);
const cv::Scalar kTruth(0, 220, 255);

cv::Mat to_bgr(const ImageView& image) {
  cv::Mat grey(image.height, image.width, CV_8UC1);
  const double scale = 255.0 / (image.max_value > 0 ? image.max_value : 255);
  for (int y = 0; y < image.height; ++y) {
    unsigned char* row = grey.ptr<unsigned char>(y);
    for (int x = 0; x < image.width; ++x) {
      row[x] = cv::saturate_cast<unsigned char>(image.at(x, y) * scale);
    }
  }
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Point2d pixel(const Vec2& p) { return cv::Point2d(p.x(), p.y()); }

// cv drawing takes integer points; shift 4 keeps a sixteenth of a pixel.
cv::Point fixed(const Vec2& p) {
  return cv::Point(static_cast<int>(std::lround(p.x() * 16)), static_cast<int>(std::lround(p.y() * 16)));
}

}  // namespace

OverlayWriter::OverlayWriter(const std::string& dir, const std::string& sequence_name,
                             const Rig& rig, const PersonDimensions& person, HandOutline outline)
    : folder_(dir + "/" + sequence_name), name_(sequence_name), rig_(rig) {
  while (folder_.size() > 1 && folder_.find("//") != std::string::npos) {
    folder_.erase(folder_.find("//"), 1);
  }
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  if (ec) {
    error_ = folder_ + ": cannot create the overlay folder: " + ec.message();
    return;
  }
  Message message;
  if (!ok(contour_.configure(person, capacity::kMaxSamplePoints, outline, message))) {
    error_ = std::string("overlay contour: ") + message.c_str();
  }
}

bool OverlayWriter::ready(std::string& error) const {
  if (error_.empty()) return true;
  error = error_;
  return false;
}

bool OverlayWriter::write(int frame, const ImageView images[], unsigned camera_mask,
                          const TrackOutput& out, const LimbPoints* truth, std::string& error) {
  written_ = 0;
  const cv::Scalar estimate_colour = out.pose_valid ? kValid : kLost;
  auto contour = std::make_unique<CameraContour>();
  for (int c = 0; c < rig_.camera_count; ++c) {
    if (!((camera_mask >> c) & 1u) || !images[c].valid()) continue;
    const Camera& camera = rig_.cameras[c];
    cv::Mat canvas = to_bgr(images[c]);

    if (ok(contour_.compute(out.phi, camera, *contour))) {
      for (int k = 0; k + 1 < contour->sample_count; ++k) {
        const ContourSample& a = contour->samples[k];
        const ContourSample& b = contour->samples[k + 1];
        if (!a.valid || !b.valid) continue;
        cv::line(canvas, fixed(a.point), fixed(b.point), estimate_colour, 2, cv::LINE_AA, 4);
      }
    }
    const Vec3* estimated[3] = {&out.points.p1, &out.points.p2, &out.points.p3};
    for (int p = 0; p < 3; ++p) {
      Vec2 px;
      if (camera.project(*estimated[p], &px) != Projection::kOk) continue;
      cv::drawMarker(canvas, cv::Point(static_cast<int>(px.x()), static_cast<int>(px.y())),
                     estimate_colour, cv::MARKER_CROSS, 12, 2);
    }
    if (truth != nullptr) {
      const Vec3* actual[3] = {&truth->p1, &truth->p2, &truth->p3};
      for (int p = 0; p < 3; ++p) {
        Vec2 px;
        if (camera.project(*actual[p], &px) != Projection::kOk) continue;
        cv::circle(canvas, fixed(px), 6 * 16, kTruth, 2, cv::LINE_AA, 4);
        cv::putText(canvas, "p" + std::to_string(p + 1), pixel(px) + cv::Point2d(8, -8),
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, kTruth, 1, cv::LINE_AA);
      }
    }
    char caption[160];
    std::snprintf(caption, sizeof caption, "%s  frame %d  cam%d  %s", name_.c_str(), frame, c,
                  track_state_name(out.state));
    cv::putText(canvas, caption, cv::Point(8, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);

    char file[64];
    std::snprintf(file, sizeof file, "/cam%d_%06d.png", c, frame);
    const std::string path = folder_ + file;
    bool written = false;
    try {
      written = cv::imwrite(path, canvas);
    } catch (const cv::Exception& e) {
      error = path + ": " + e.what();
      return false;
    }
    if (!written) {
      error = path + ": cannot write the overlay image";
      return false;
    }
    ++written_;
  }
  return true;
}

}  // namespace eval
}  // namespace moccd
