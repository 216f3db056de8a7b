// Whether a camera's image carries any spatial structure, or is i.i.d. noise (a sensor or readout
// failure: bit errors, a disconnected data line, a noise fault of the file HAL). A lens images the
// scene through a point spread function wider than a pixel and a scene is made of surfaces larger
// than a pixel, so in a real image neighbouring pixels are strongly correlated wherever there is
// anything to see (an edge, texture, shading); only the pixel noise is independent from pixel to
// pixel. An image in which no tile has a neighbour correlation above the threshold shows nothing
// stronger than its own noise: it gives the tracker no edge to fit, and fused with the other
// cameras it would only add a confident-looking but empty term. Such an image is left out like a
// missing one. A constant tile (black, saturated) has no structure either. No heap.
#pragma once

#include "moccd/image.hpp"

namespace moccd {
namespace hal {

// Side of the square tiles the correlation is measured on: small enough that one edge of the
// limb against the background fills a good part of a tile, large enough (1024 pixels) that the
// correlation of i.i.d. noise stays near 0 (standard deviation about 1/32 per tile).
inline constexpr int kStructureTile = 32;

// Default threshold on the largest tile correlation. The correlation of neighbouring pixels in a
// tile is about S / (S + N) for a signal variance S and independent pixel noise N; 0.5 means the
// tile's signal is as strong as its noise, which a step of twice the noise's standard deviation
// across the tile gives. i.i.d. noise gives 0 +- 0.03 per tile, so 0.5 is more than ten standard
// deviations away even as the largest of a VGA image's 300 tiles.
inline constexpr double kDefaultMinTileCorrelation = 0.5;

// Correlation of neighbouring pixels (horizontal and vertical pairs) in the tile of `image` at
// (x0, y0) of size w x h: 1 - mean squared difference / (2 variance); 0 for a constant tile.
double tile_correlation(const ImageView& image, int x0, int y0, int w, int h);

// The largest tile correlation over the image (tiles of kStructureTile, the last row and column
// of tiles reach to the border; an image smaller than a tile is one tile). 0 for an invalid view.
double max_tile_correlation(const ImageView& image);

// Whether some tile's correlation reaches `min_correlation`. Stops at the first such tile, so a
// real image costs a few tiles; only an image without structure is read to its end.
bool has_structure(const ImageView& image, double min_correlation);

}  // namespace hal
}  // namespace moccd
