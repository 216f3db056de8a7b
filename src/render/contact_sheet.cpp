#include "render/contact_sheet.hpp"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "moccd/io/sequence.hpp"

namespace moccd {
namespace render {

Status make_contact_sheet(const std::string& dir, const std::string& png_path, int frames_shown,
                          std::string& error) {
  SequenceInfo info;
  Rig rig;
  Status s = load_sequence(dir, info, rig, error);
  if (!ok(s)) return s;
  std::vector<GroundTruthRow> truth;
  s = load_ground_truth(dir, truth, error);
  if (!ok(s)) return s;
  if (frames_shown < 1) frames_shown = 1;
  if (frames_shown > info.frames) frames_shown = info.frames;

  const double scale = 0.5;
  const int tile_w = static_cast<int>(rig.cameras[0].intrinsics().width * scale);
  const int tile_h = static_cast<int>(rig.cameras[0].intrinsics().height * scale);
  const int header = 28, caption = 18;
  cv::Mat sheet(header + frames_shown * (tile_h + caption), rig.camera_count * tile_w, CV_8UC3,
                cv::Scalar(40, 40, 40));
  char title[256];
  std::snprintf(title, sizeof title, "%s  %s / %s  forearm %.3f m  hand %.3f m  %d frames", info.name.c_str(),
                info.motion.c_str(), info.configuration.c_str(), info.person.forearm_length,
                info.person.hand_length, info.frames);
  cv::putText(sheet, title, cv::Point(8, 19), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);

  for (int row = 0; row < frames_shown; ++row) {
    const int frame = frames_shown == 1 ? 0 : row * (info.frames - 1) / (frames_shown - 1);
    const GroundTruthRow* gt = nullptr;
    for (const GroundTruthRow& r : truth) {
      if (r.frame == frame) gt = &r;
    }
    for (int c = 0; c < rig.camera_count; ++c) {
      char name[64];
      frame_image_path("", c, frame, name, sizeof name);
      const cv::Mat raw = cv::imread(info.dir + name, cv::IMREAD_UNCHANGED);
      if (raw.empty()) {
        error = info.dir + name + ": cannot read the image";
        return Status::kMissing;
      }
      cv::Mat grey8;
      if (raw.depth() == CV_16U) {
        double lo, hi;
        cv::minMaxLoc(raw, &lo, &hi);
        raw.convertTo(grey8, CV_8U, 255.0 / std::max(hi, 1.0));
      } else {
        grey8 = raw;
      }
      cv::Mat tile;
      cv::resize(grey8, tile, cv::Size(tile_w, tile_h), 0, 0, cv::INTER_AREA);
      cv::cvtColor(tile, tile, cv::COLOR_GRAY2BGR);
      if (gt != nullptr) {
        const Vec3 points[3] = {gt->points.p1, gt->points.p2, gt->points.p3};
        const cv::Scalar colours[3] = {cv::Scalar(0, 0, 255), cv::Scalar(0, 220, 0), cv::Scalar(255, 80, 0)};
        cv::Point2d px[3];
        bool visible[3];
        for (int k = 0; k < 3; ++k) {
          Vec2 p;
          visible[k] = rig.cameras[c].project(points[k], &p) == Projection::kOk;
          px[k] = cv::Point2d(p.x() * scale, p.y() * scale);
        }
        for (int k = 0; k < 2; ++k) {
          if (visible[k] && visible[k + 1]) cv::line(tile, px[k], px[k + 1], cv::Scalar(0, 220, 255), 1, cv::LINE_AA);
        }
        for (int k = 0; k < 3; ++k) {
          if (visible[k]) cv::circle(tile, px[k], 3, colours[k], 1, cv::LINE_AA);
        }
      }
      tile.copyTo(sheet(cv::Rect(c * tile_w, header + row * (tile_h + caption), tile_w, tile_h)));
      std::snprintf(name, sizeof name, "cam%d  frame %d", c, frame);
      cv::putText(sheet, name, cv::Point(c * tile_w + 6, header + row * (tile_h + caption) + tile_h + 13),
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(220, 220, 220), 1, cv::LINE_AA);
    }
  }
  if (!cv::imwrite(png_path, sheet)) {
    error = png_path + ": cannot write the contact sheet";
    return Status::kIoError;
  }
  return Status::kOk;
}

}  // namespace render
}  // namespace moccd
