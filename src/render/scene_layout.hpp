// The cluttered static scene behind the actor: a wall at 1.3-1.8 m behind the limb covered with
// real photographs (Debian's opencv-doc examples), a floor, a slanted partition with a photograph
// (parallax between the cameras), a table below the hand, and 3D clutter (boxes, pipes, bars) with
// strong edges placed around the limb's part of the view, all drawn from the seed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/scene_primitives.hpp"
#include "render/texture.hpp"

namespace moccd {
namespace render {

// Photographs for the backgrounds, loaded once and shared read-only by every thread.
class PhotoLibrary {
 public:
  // Loads the photographs of `dir` that the renderer knows (see the .cpp); fails when fewer than
  // four could be read, naming the folder.
  bool load(const std::string& dir, std::string& error);
  int size() const { return static_cast<int>(photos_.size()); }
  const PhotoTexture* photo(int i) const { return photos_[static_cast<std::size_t>(i)].get(); }

 private:
  std::vector<std::unique_ptr<PhotoTexture>> photos_;
};

// Default folder of the photographs (Debian package opencv-doc).
const char* default_photo_dir();

struct LayoutParameters {
  double distance = 1.2;    // mean distance of the limb from the rig
  Vec3 limb_centre = Vec3(0, 0.05, 1.2);  // where the limb is, for placing clutter around it
  std::uint64_t seed = 1;
};

StaticScene make_scene(const LayoutParameters& parameters, const PhotoLibrary& photos);

}  // namespace render
}  // namespace moccd
