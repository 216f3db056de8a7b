// A vertical pole carried sideways across the view between the rig and the limb, for sequences in
// which the limb is occluded: a cylinder (infinite in height) at half the limb's distance that
// crosses from left to right at constant speed during the middle half of the sequence. Nearer
// than the limb and the scene everywhere, so it is painted over both; its vertical edges are
// antialiased with 4 samples a pixel across them.
#pragma once

#include <cstdint>
#include <vector>

#include "render/raycaster.hpp"

namespace moccd {
namespace render {

struct Occluder {
  double radius = 0.06;  // metres
  double depth = 0.6;    // z of the axis (world frame: the rig looks along +z)
  double x_start = -1, x_end = 1;  // x of the axis at the start and end of the crossing
  double t_start = 0, t_end = 1;   // seconds
  double albedo = 0.3;
};

// The pole of a sequence of `duration` seconds with the limb at `limb_distance`: crossing during
// the middle half of the sequence, from 1.1 depths left of the rig to 1.1 depths right of it
// (47 degrees off the axis: beyond the edges of every rig preset's view).
Occluder make_occluder(double limb_distance, double duration);

// x of the pole's axis at `time` (before the crossing: x_start, after it: x_end).
double occluder_x(const Occluder& occluder, double time);

// Paints the pole at `time` over `image` (the scene's radiance as `rays`' camera sees it) and
// sets the label of each pixel whose centre ray hits it to 0 (scene). Returns the pixel box it
// painted (empty where the pole is out of view).
PixelBox paint_occluder(const Occluder& occluder, double time, const CameraRays& rays, const Lighting& light,
                        Image& image, std::vector<std::uint8_t>* labels);

}  // namespace render
}  // namespace moccd
