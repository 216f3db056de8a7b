// The histogram figure: bar heights proportional to the counts, one bar per non-empty bucket and
// point, title and labels escaped in the SVG.
#include <Eigen/Core>

#include <string>

#include "moccd/eval/histogram.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd::eval;

namespace {

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_GROUP(EvalHistogram){};

TEST(EvalHistogram, BarsFollowCounts) {
  Summary s;
  s.buckets[0][0] = 4;  // p1 very good
  s.buckets[1][1] = 2;  // p2 good
  s.buckets[2][4] = 1;  // p3 insufficient
  const Drawing d = histogram_drawing(s, "t");
  // Three data bars and three legend swatches.
  LONGS_EQUAL(6, d.boxes.size());
  const Box& p1 = d.boxes[0];
  const Box& p2 = d.boxes[1];
  const Box& p3 = d.boxes[2];
  DOUBLES_EQUAL(2.0 * p2.height, p1.height, 1e-9);
  DOUBLES_EQUAL(4.0 * p3.height, p1.height, 1e-9);
  // Same baseline; left to right in bucket order.
  DOUBLES_EQUAL(p1.y + p1.height, p2.y + p2.height, 1e-9);
  CHECK(p1.x < p2.x);
  CHECK(p2.x < p3.x);
  // Within the canvas.
  CHECK(p1.y > 0);
  CHECK(p3.x + p3.width < d.width);
}

TEST(EvalHistogram, SvgHasEveryShapeAndEscapesText) {
  Summary s;
  s.buckets[0][2] = 3;
  const Drawing d = histogram_drawing(s, "moccd <cv> & more");
  const std::string svg = svg_of(d);
  CHECK(svg.find("<svg ") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
  CHECK(svg.find("moccd &lt;cv&gt; &amp; more") != std::string::npos);
  LONGS_EQUAL(d.labels.size(), count_of(svg, "<text "));
  LONGS_EQUAL(d.lines.size(), count_of(svg, "<line "));
  LONGS_EQUAL(d.boxes.size() + 1, count_of(svg, "<rect "));  // plus the background
  CHECK(svg.find("insufficient") != std::string::npos);
}
