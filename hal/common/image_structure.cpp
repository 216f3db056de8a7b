#include "moccd/hal/image_structure.hpp"

#include <cstddef>
#include <cstdint>

namespace moccd {
namespace hal {

double tile_correlation(const ImageView& image, int x0, int y0, int w, int h) {
  if (w < 2 || h < 2) return 0;
  // Integer sums: exact, and within 64 bits for 16-bit samples and tiles up to 2^14 pixels.
  std::uint64_t sum = 0, sum_sq = 0, diff_sq = 0;
  for (int y = y0; y < y0 + h; ++y) {
    const std::uint16_t* row = image.pixels + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.stride);
    const bool last_row = y == y0 + h - 1;
    const std::uint16_t* below = last_row ? row : row + image.stride;
    for (int x = x0; x < x0 + w; ++x) {
      const std::int64_t v = row[x];
      sum += static_cast<std::uint64_t>(v);
      sum_sq += static_cast<std::uint64_t>(v * v);
      if (x + 1 < x0 + w) {
        const std::int64_t d = row[x + 1] - v;
        diff_sq += static_cast<std::uint64_t>(d * d);
      }
      if (!last_row) {
        const std::int64_t d = below[x] - v;
        diff_sq += static_cast<std::uint64_t>(d * d);
      }
    }
  }
  const double n = static_cast<double>(w) * h;
  const double pairs = static_cast<double>(w - 1) * h + static_cast<double>(h - 1) * w;
  const double mean = static_cast<double>(sum) / n;
  const double variance = static_cast<double>(sum_sq) / n - mean * mean;
  // Below a hundredth of a grey level squared the tile is constant up to rounding.
  if (variance < 1e-2) return 0;
  return 1.0 - static_cast<double>(diff_sq) / pairs / (2.0 * variance);
}

namespace {

// Calls visit(correlation) for every tile until it returns true; whether one did.
template <typename Visit>
bool for_each_tile(const ImageView& image, Visit visit) {
  if (!image.valid()) return false;
  const int tw = image.width < kStructureTile ? image.width : kStructureTile;
  const int th = image.height < kStructureTile ? image.height : kStructureTile;
  const int columns = image.width / tw, rows = image.height / th;
  for (int ty = 0; ty < rows; ++ty) {
    const int y0 = ty * th;
    const int h = ty == rows - 1 ? image.height - y0 : th;
    for (int tx = 0; tx < columns; ++tx) {
      const int x0 = tx * tw;
      const int w = tx == columns - 1 ? image.width - x0 : tw;
      if (visit(tile_correlation(image, x0, y0, w, h))) return true;
    }
  }
  return false;
}

}  // namespace

double max_tile_correlation(const ImageView& image) {
  double best = 0;
  for_each_tile(image, [&](double r) {
    if (r > best) best = r;
    return false;
  });
  return best;
}

bool has_structure(const ImageView& image, double min_correlation) {
  return for_each_tile(image, [&](double r) { return r >= min_correlation; });
}

}  // namespace hal
}  // namespace moccd
