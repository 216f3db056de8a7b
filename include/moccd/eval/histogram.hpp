// The result histogram of the paper's figures 7 to 12: the five buckets on the abscissa, one bar
// per point (p1, p2, p3) in each, the number of sequences on the ordinate. The layout is computed
// once as plain shapes; svg_of() writes them as SVG and the evaluation tool rasterises the same
// shapes for PNG, so both formats show the same figure.
#pragma once

#include <string>
#include <vector>

#include "moccd/eval/scoring.hpp"

namespace moccd {
namespace eval {

struct Rgb {
  unsigned char r, g, b;
};

struct Box {  // axis-aligned, filled; y grows downwards as in images
  double x, y, width, height;
  Rgb fill;
};

struct Segment2 {
  double x0, y0, x1, y1;
  Rgb colour;
};

enum class Anchor { kStart, kMiddle, kEnd };

struct Label {
  double x, y;  // baseline point
  double size;  // font size in pixels
  Anchor anchor;
  std::string text;
  Rgb colour;
};

struct Drawing {
  int width = 0, height = 0;
  std::vector<Box> boxes;
  std::vector<Segment2> lines;
  std::vector<Label> labels;
};

Drawing histogram_drawing(const Summary& summary, const std::string& title);

std::string svg_of(const Drawing& drawing);

}  // namespace eval
}  // namespace moccd
