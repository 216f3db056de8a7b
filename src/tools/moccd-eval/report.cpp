#include "report.hpp"

#include <cerrno>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "moccd/eval/json_writer.hpp"

namespace moccd {
namespace eval {
namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buffer[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

std::string read_cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, 10, "model name") == 0) {
      const std::size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  }
  return "unknown";
}

void write_settings(JsonWriter& j, const char* name, const std::vector<TrackerSetting>& settings) {
  j.key(name).begin_object();
  for (const TrackerSetting& setting : settings) {
    j.key(setting.key);
    if (setting.numeric) {
      j.value(setting.number);
    } else {
      j.value(setting.yaml);
    }
  }
  j.end_object();
}

bool ends_with(const std::string& text, const std::string& tail) {
  return text.size() >= tail.size() && text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

void conclude(EvalReport& report) {
  std::vector<SequenceScore> completed;
  std::vector<double> step_ms;
  report.frames = 0;
  report.lost_frames = 0;
  for (const SequenceRun& run : report.runs) {
    report.frames += run.score.frames;
    report.lost_frames += run.score.lost_frames;
    step_ms.insert(step_ms.end(), run.step_ms.begin(), run.step_ms.end());
    if (run.error.empty()) completed.push_back(run.score);
  }
  report.summary = summarise(completed);
  report.ms_per_frame = median(step_ms);
  report.cpu = read_cpu_model();
  report.cores = static_cast<int>(std::thread::hardware_concurrency());
}

std::string table_text(const EvalReport& r) {
  std::string t;
  std::size_t width = 8;
  for (const SequenceRun& run : r.runs) width = std::max(width, run.score.name.size());
  const int w = static_cast<int>(width);
  if (r.options.method == "moccd") {
    t += "tracker settings: " + settings_text(r.options.tracker.changed()) + "\n\n";
  }
  t += format("%-*s %6s %5s %8s %8s %8s  %-12s %-12s %-12s\n", w, "sequence", "frames", "lost",
              "p1 [cm]", "p2 [cm]", "p3 [cm]", "p1", "p2", "p3");
  for (const SequenceRun& run : r.runs) {
    const SequenceScore& s = run.score;
    if (!run.error.empty()) {
      t += format("%-*s %6d %5d  FAILED: %s\n", w, s.name.empty() ? "?" : s.name.c_str(), s.frames,
                  s.lost_frames, run.error.c_str());
      continue;
    }
    if (!s.scored()) {
      t += format("%-*s %6d %5d  no ground truth in any frame: not scored\n", w, s.name.c_str(),
                  s.frames, s.lost_frames);
      continue;
    }
    t += format("%-*s %6d %5d %8.2f %8.2f %8.2f  %-12s %-12s %-12s\n", w, s.name.c_str(), s.frames,
                s.lost_frames, 100 * s.mean_error_m[0], 100 * s.mean_error_m[1],
                100 * s.mean_error_m[2], bucket_name(s.bucket(0)), bucket_name(s.bucket(1)),
                bucket_name(s.bucket(2)));
    if (run.missing_images > 0) {
      t += format("%-*s   warning: %d images missing or unreadable, first: %s\n", w, "",
                  run.missing_images, run.first_missing.c_str());
    }
    if (run.skewed_images + run.frozen_images + run.unstructured_images > 0) {
      t += format("%-*s   camera screen left out %d images: %d stamped apart, %d frozen, %d without structure\n",
                  w, "", run.skewed_images + run.frozen_images + run.unstructured_images,
                  run.skewed_images, run.frozen_images, run.unstructured_images);
    }
  }
  t += "\n";
  t += format("%-10s", "buckets");
  for (int b = 0; b < kBucketCount; ++b) t += format(" %13s", bucket_name(static_cast<Bucket>(b)));
  t += "\n";
  for (int p = 0; p < kPointCount; ++p) {
    t += format("%-10s", point_name(p));
    for (int b = 0; b < kBucketCount; ++b) t += format(" %13d", r.summary.buckets[p][b]);
    t += "\n";
  }
  const Summary& s = r.summary;
  t += format("\nrecognition rate: %.1f %% (%d of %d sequence-point pairs not insufficient, %d "
              "sequences scored)\n",
              100 * s.recognition_rate, s.pairs - s.insufficient_pairs, s.pairs, s.scored_sequences);
  t += format("method %s, filters %s, cameras %s\n", r.options.method.c_str(),
              filters_text(r.options.filters).c_str(), cameras_text(r.cameras).c_str());
  t += format("tracking step: median %.2f ms per frame (%.1f frames/s); %ld frames, %ld lost; wall "
              "time %.1f s on %d thread%s\n",
              r.ms_per_frame, r.ms_per_frame > 0 ? 1000.0 / r.ms_per_frame : 0.0, r.frames,
              r.lost_frames, r.wall_time_s, r.threads, r.threads == 1 ? "" : "s");
  return t;
}

std::string json_text(const EvalReport& r) {
  JsonWriter j;
  j.begin_object();
  j.key("version").value(1);
  j.key("method").value(r.options.method);
  j.key("filters").begin_array();
  for (const MotionModel m : r.options.filters) j.value(motion_model_name(m));
  j.end_array();
  j.key("cameras").begin_array();
  for (const int c : r.cameras) j.value(c);
  j.end_array();
  j.key("threads").value(r.threads);
  if (r.options.method == "moccd") {
    // By their dotted keys, numbers as numbers, the rest as their YAML text: the settings that
    // --config, --set, --filters or --cameras gave or changed, then every setting the tracker ran
    // with (so that a reader knows the defaults of this build too).
    write_settings(j, "tracker_settings", r.options.tracker.changed());
    write_settings(j, "tracker_config", tracker_settings(r.options.tracker.config()));
  }
  j.key("recognition_rate").value(r.summary.recognition_rate);
  j.key("pairs").value(r.summary.pairs);
  j.key("insufficient_pairs").value(r.summary.insufficient_pairs);
  j.key("bucket_names").begin_array();
  for (int b = 0; b < kBucketCount; ++b) j.value(bucket_name(static_cast<Bucket>(b)));
  j.end_array();
  j.key("buckets").begin_object();
  for (int p = 0; p < kPointCount; ++p) {
    j.key(point_name(p)).begin_array();
    for (int b = 0; b < kBucketCount; ++b) j.value(r.summary.buckets[p][b]);
    j.end_array();
  }
  j.end_object();
  j.key("ms_per_frame").value(r.ms_per_frame);
  j.key("frames").value(static_cast<int>(r.frames));
  j.key("lost_frames").value(static_cast<int>(r.lost_frames));
  j.key("wall_time_s").value(r.wall_time_s);
  j.key("machine").begin_object();
  j.key("cpu").value(r.cpu);
  j.key("cores").value(r.cores);
  j.end_object();
  j.key("sequences").begin_array();
  for (std::size_t i = 0; i < r.runs.size(); ++i) {
    const SequenceRun& run = r.runs[i];
    const SequenceScore& s = run.score;
    const bool scored = run.error.empty() && s.scored();
    j.begin_object();
    j.key("name").value(s.name);
    j.key("dir").value(r.dirs[i]);
    j.key("frames").value(s.frames);
    j.key("scored_frames").value(s.scored_frames);
    j.key("lost_frames").value(s.lost_frames);
    for (const char* what : {"mean_error_m", "max_error_m"}) {
      const double* values = std::strcmp(what, "mean_error_m") == 0 ? s.mean_error_m : s.max_error_m;
      j.key(what).begin_object();
      for (int p = 0; p < kPointCount; ++p) {
        j.key(point_name(p));
        if (scored) {
          j.value(values[p]);
        } else {
          j.null();
        }
      }
      j.end_object();
    }
    j.key("buckets").begin_object();
    for (int p = 0; p < kPointCount; ++p) {
      j.key(point_name(p));
      if (scored) {
        j.value(bucket_name(s.bucket(p)));
      } else {
        j.null();
      }
    }
    j.end_object();
    j.key("ms_per_frame").value(median(run.step_ms));
    j.key("missing_images").value(run.missing_images);
    j.key("screened_out").begin_object();
    j.key("skewed").value(run.skewed_images);
    j.key("frozen").value(run.frozen_images);
    j.key("unstructured").value(run.unstructured_images);
    j.end_object();
    j.key("error");
    if (run.error.empty()) {
      j.null();
    } else {
      j.value(run.error);
    }
    j.end_object();
  }
  j.end_array();
  j.end_object();
  return j.text() + "\n";
}

std::string plot_title(const EvalReport& r) {
  std::string title = r.options.method;
  if (r.options.method != "pf") title += " " + filters_text(r.options.filters);
  title += ", cameras " + cameras_text(r.cameras);
  title += format(": recognition rate %.1f %% (%d sequences)", 100 * r.summary.recognition_rate,
                  r.summary.scored_sequences);
  return title;
}

bool write_text_file(const std::string& path, const std::string& text, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    error = path + ": cannot write: " + std::strerror(errno);
    return false;
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

bool write_plot(const Drawing& d, const std::string& path, std::string& error) {
  if (!ends_with(path, ".png") && !ends_with(path, ".PNG")) {
    return write_text_file(path, svg_of(d), error);
  }
  // The same shapes rasterised; OpenCV's Hershey font stands in for the SVG's sans-serif.
  cv::Mat canvas(d.height, d.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto bgr = [](Rgb c) { return cv::Scalar(c.b, c.g, c.r); };
  for (const Segment2& l : d.lines) {
    cv::line(canvas, cv::Point(static_cast<int>(std::lround(l.x0)), static_cast<int>(std::lround(l.y0))),
             cv::Point(static_cast<int>(std::lround(l.x1)), static_cast<int>(std::lround(l.y1))),
             bgr(l.colour), 1, cv::LINE_AA);
  }
  for (const Box& b : d.boxes) {
    cv::rectangle(canvas, cv::Rect2d(b.x, b.y, b.width, b.height), bgr(b.fill), cv::FILLED);
  }
  for (const Label& t : d.labels) {
    const double scale = t.size / 30.0;
    int baseline = 0;
    const cv::Size size = cv::getTextSize(t.text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
    double x = t.x;
    if (t.anchor == Anchor::kMiddle) x -= size.width / 2.0;
    if (t.anchor == Anchor::kEnd) x -= size.width;
    cv::putText(canvas, t.text, cv::Point(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(t.y))),
                cv::FONT_HERSHEY_SIMPLEX, scale, bgr(t.colour), 1, cv::LINE_AA);
  }
  try {
    if (cv::imwrite(path, canvas)) return true;
  } catch (const cv::Exception& e) {
    error = path + ": " + e.what();
    return false;
  }
  error = path + ": cannot write the PNG";
  return false;
}

}  // namespace eval
}  // namespace moccd
