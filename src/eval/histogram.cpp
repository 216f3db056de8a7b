#include "moccd/eval/histogram.hpp"

#include <algorithm>
#include <cstdio>

namespace moccd {
namespace eval {
namespace {

constexpr int kWidth = 760;
constexpr int kHeight = 460;
constexpr double kLeft = 64, kRight = 24, kTop = 64, kBottom = 72;

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrey{200, 200, 200};
// One colour per point, distinguishable in grey print and for red-green colour blindness.
constexpr Rgb kPointColour[kPointCount] = {{31, 119, 180}, {255, 127, 14}, {120, 120, 120}};

const char* const kBucketRange[kBucketCount] = {"[0, 3) cm", "[3, 6) cm", "[6, 9) cm",
                                                "[9, 12) cm", "[12 cm, inf)"};

// Tick spacing for the count axis: 1, 2 or 5 times a power of ten, at most 10 ticks.
int tick_step(int max_count) {
  int step = 1;
  for (;;) {
    for (const int m : {1, 2, 5}) {
      if (max_count / (step * m) <= 10) return step * m;
    }
    step *= 10;
  }
}

std::string escape_xml(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string colour(Rgb c) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

}  // namespace

Drawing histogram_drawing(const Summary& summary, const std::string& title) {
  Drawing d;
  d.width = kWidth;
  d.height = kHeight;
  const double plot_w = kWidth - kLeft - kRight;
  const double plot_h = kHeight - kTop - kBottom;
  const double x0 = kLeft, y0 = kTop + plot_h;  // origin of the axes

  int max_count = 1;
  for (const auto& point : summary.buckets) {
    for (const int n : point) max_count = std::max(max_count, n);
  }
  const int step = tick_step(max_count);
  const int axis_max = (max_count + step - 1) / step * step;
  const double per_count = plot_h / axis_max;

  d.labels.push_back({kWidth / 2.0, 28, 17, Anchor::kMiddle, title, kBlack});

  for (int tick = 0; tick <= axis_max; tick += step) {
    const double y = y0 - tick * per_count;
    if (tick > 0) d.lines.push_back({x0, y, x0 + plot_w, y, kGrey});
    d.lines.push_back({x0 - 5, y, x0, y, kBlack});
    d.labels.push_back({x0 - 8, y + 4, 12, Anchor::kEnd, std::to_string(tick), kBlack});
  }
  d.labels.push_back({16, kTop - 12, 12, Anchor::kStart, "sequences", kBlack});

  const double group_w = plot_w / kBucketCount;
  const double bar_w = group_w * 0.24;
  for (int b = 0; b < kBucketCount; ++b) {
    const double centre = x0 + (b + 0.5) * group_w;
    for (int p = 0; p < kPointCount; ++p) {
      const int n = summary.buckets[p][b];
      const double x = centre + (p - 1.5) * bar_w;
      const double h = n * per_count;
      if (n > 0) d.boxes.push_back({x, y0 - h, bar_w, h, kPointColour[p]});
      d.labels.push_back({x + bar_w / 2, y0 - h - 4, 11, Anchor::kMiddle, std::to_string(n), kBlack});
    }
    d.labels.push_back({centre, y0 + 20, 13, Anchor::kMiddle, bucket_name(static_cast<Bucket>(b)),
                        kBlack});
    d.labels.push_back({centre, y0 + 37, 11, Anchor::kMiddle, kBucketRange[b], kBlack});
  }
  d.lines.push_back({x0, y0, x0 + plot_w, y0, kBlack});
  d.lines.push_back({x0, y0, x0, kTop, kBlack});
  d.labels.push_back({x0 + plot_w / 2, kHeight - 10, 12, Anchor::kMiddle,
                      "mean distance to the ground truth per sequence and point", kBlack});

  // Legend, top right inside the plot.
  for (int p = 0; p < kPointCount; ++p) {
    const double lx = x0 + plot_w - 246 + p * 84, ly = kTop - 22;
    d.boxes.push_back({lx, ly - 10, 12, 12, kPointColour[p]});
    static const char* const kLegend[kPointCount] = {"p1 elbow", "p2 wrist", "p3 tip"};
    d.labels.push_back({lx + 16, ly, 11, Anchor::kStart, kLegend[p], kBlack});
  }
  return d;
}

std::string svg_of(const Drawing& d) {
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(d.width) +
       "\" height=\"" + std::to_string(d.height) + "\" viewBox=\"0 0 " + std::to_string(d.width) +
       " " + std::to_string(d.height) + "\" font-family=\"sans-serif\">\n";
  s += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  for (const Segment2& l : d.lines) {
    s += "<line x1=\"" + number(l.x0) + "\" y1=\"" + number(l.y0) + "\" x2=\"" + number(l.x1) +
         "\" y2=\"" + number(l.y1) + "\" stroke=\"" + colour(l.colour) + "\" stroke-width=\"1\"/>\n";
  }
  for (const Box& b : d.boxes) {
    s += "<rect x=\"" + number(b.x) + "\" y=\"" + number(b.y) + "\" width=\"" + number(b.width) +
         "\" height=\"" + number(b.height) + "\" fill=\"" + colour(b.fill) + "\"/>\n";
  }
  for (const Label& t : d.labels) {
    const char* anchor = t.anchor == Anchor::kStart ? "start" : t.anchor == Anchor::kMiddle ? "middle" : "end";
    s += "<text x=\"" + number(t.x) + "\" y=\"" + number(t.y) + "\" font-size=\"" + number(t.size) +
         "\" text-anchor=\"" + anchor + "\" fill=\"" + colour(t.colour) + "\">" +
         escape_xml(t.text) + "</text>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace eval
}  // namespace moccd
