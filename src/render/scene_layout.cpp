#include "render/scene_layout.hpp"

#include <sys/stat.h>

#include <cmath>

#include "render/random.hpp"
#include "render/rotations.hpp"

namespace moccd {
namespace render {
namespace {

// Photographs with strong, varied structure (buildings, boards, objects, text, chessboards).
const char* const kPhotoNames[] = {
    "building.jpg", "home.jpg",   "board.jpg",  "fruits.jpg",  "baboon.jpg",   "aloeL.jpg",
    "left01.jpg",   "box_in_scene.png", "graf1.png", "messi5.jpg", "pic1.png", "pic3.png",
    "stuff.jpg",    "notes.png",  "sudoku.png",    "orange.jpg",   "blox.jpg",
    "leuvenA.jpg",  "starry_night.jpg", "basketball1.png", "apple.jpg", "butterfly.jpg", "rubberwhale1.png", "smarties.png", "cards.png", "aero1.jpg"};

Material photo_material(const PhotoLibrary& photos, Random& r, double albedo = 0.5) {
  Material m;
  m.pattern = Material::Pattern::kPhoto;
  m.photo = photos.photo(static_cast<int>(r.next() % static_cast<std::uint64_t>(photos.size())));
  m.albedo = albedo;
  return m;
}

// An upright photograph of `width` metres, keeping its aspect ratio, facing -z.
Quad poster(const Vec3& top_left, double width, const Material& m, double yaw = 0) {
  const double aspect = m.photo != nullptr ? static_cast<double>(m.photo->height()) / m.photo->width() : 0.75;
  const Mat3 R = rotation_y(yaw);
  return Quad{top_left, R * Vec3(width, 0, 0), R * Vec3(0, width * aspect, 0), m};
}

}  // namespace

const char* default_photo_dir() { return "/usr/share/doc/opencv-doc/examples/data"; }

bool PhotoLibrary::load(const std::string& dir, std::string& error) {
  photos_.clear();
  for (const char* name : kPhotoNames) {
    const std::string path = dir + "/" + name;
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) continue;  // not every release ships every photograph
    auto photo = std::make_unique<PhotoTexture>();
    std::string ignored;
    if (photo->load(path, ignored)) photos_.push_back(std::move(photo));
  }
  if (photos_.size() < 4) {
    error = dir + ": fewer than 4 of the background photographs found (install opencv-doc)";
    return false;
  }
  return true;
}

StaticScene make_scene(const LayoutParameters& lp, const PhotoLibrary& photos) {
  Random r(hash_key(lp.seed, 0x5CE7E));
  StaticScene scene;
  const double D = lp.distance;
  const double wall_z = D + r.uniform(1.3, 1.8);
  const double floor_y = r.uniform(1.1, 1.35);  // the rig is mounted about 1.2 m above the floor

  // Wall, floor and ceiling: big enough that every ray ends somewhere.
  scene.quads.push_back(Quad{Vec3(-6, -4, wall_z), Vec3(12, 0, 0), Vec3(0, 4 + floor_y, 0),
                             make_material(Material::Pattern::kConcrete, r.uniform(0.45, 0.6), 0.25, 0.35)});
  scene.quads.push_back(Quad{Vec3(-6, floor_y, 0.2), Vec3(12, 0, 0), Vec3(0, 0, wall_z - 0.2),
                             make_material(Material::Pattern::kConcrete, r.uniform(0.25, 0.4), 0.35, 0.25)});
  scene.quads.push_back(Quad{Vec3(-6, -4, 0.2), Vec3(12, 0, 0), Vec3(0, 0, wall_z),
                             make_material(Material::Pattern::kUniform, 0.6, 0, 1)});

  // Posters: a dense, overlapping collage over the visible part of the wall.
  const double half_width = 0.68 * wall_z, half_height = 0.52 * wall_z;
  const int posters = 9 + static_cast<int>(r.next() % 4);
  for (int i = 0; i < posters; ++i) {
    const double w = r.uniform(0.35, 0.9) * wall_z / 2.0;
    const double y = r.uniform(-half_height - 0.2, half_height - 0.3);  // y before x: random.hpp says why
    const double x = r.uniform(-half_width - 0.2, half_width - 0.2);
    const Vec3 corner(x, y, wall_z - 0.002 - 0.002 * i);
    scene.quads.push_back(poster(corner, w, photo_material(photos, r, r.uniform(0.4, 0.6))));
  }

  // A slanted partition with a photograph, half way between the limb and the wall.
  {
    const double side = r.sign();
    const double z = D + r.uniform(0.5, 0.8);
    const Vec3 corner(side * r.uniform(0.25, 0.45) * z - 0.3, -0.55, z);
    const double slant = side * r.uniform(0.4, 0.8);  // last argument first: random.hpp says why
    const Material photo = photo_material(photos, r);
    const double width = r.uniform(0.45, 0.7);
    scene.quads.push_back(poster(corner, width, photo, slant));
  }

  // A table below the working hand, its front edge a strong horizontal line. It starts right of
  // the elbow, so the person (torso at the left of the view) stands beside it, not in it.
  {
    const double top = lp.limb_centre.y() + r.uniform(0.22, 0.32);
    const double left = lp.limb_centre.x() - r.uniform(0.05, 0.15);
    const double length = r.uniform(1.0, 1.6);
    const double front = D + r.uniform(0.05, 0.2), back = front + r.uniform(0.5, 0.7);
    Box table;
    table.center = Vec3(left + 0.5 * length, top + 0.02, 0.5 * (front + back));
    table.half = Vec3(0.5 * length, 0.02, 0.5 * (back - front));
    table.material = (r.next() & 1) ? make_material(Material::Pattern::kStripes, r.uniform(0.3, 0.55), 0.12, 0.02)
                                    : make_material(Material::Pattern::kConcrete, r.uniform(0.3, 0.7), 0.3, 0.08);
    scene.boxes.push_back(table);
  }

  // Clutter around the limb's part of the view, behind the limb.
  const Vec3 c = lp.limb_centre;
  const int boxes = 3 + static_cast<int>(r.next() % 3);
  for (int i = 0; i < boxes; ++i) {
    Box b;
    double z = D + r.uniform(0.4, 1.1);
    const double x = c.x() + r.uniform(-0.35, 0.55) * z;
    if (x < c.x() - 0.1) z += 0.4;  // the torso is at the left, 0.2-0.45 m behind the elbow
    b.center = Vec3(x, c.y() + r.uniform(-0.35, 0.25) * z, z);
    const double half_z = r.uniform(0.05, 0.15);  // z, y, x: random.hpp says why
    const double half_y = r.uniform(0.05, 0.18);
    const double half_x = r.uniform(0.05, 0.18);
    b.half = Vec3(half_x, half_y, half_z);
    const double roll = r.uniform(-0.15, 0.15);
    const double yaw = r.uniform(-0.7, 0.7);
    b.axes = rotation_y(yaw) * rotation_z(roll);
    b.material = (r.next() & 1) ? photo_material(photos, r, r.uniform(0.35, 0.65))
                                : make_material(Material::Pattern::kUniform, r.uniform(0.1, 0.9), 0, 1);
    scene.boxes.push_back(b);
  }
  // Pipes and posts: long vertical or slanted cylinders.
  const int pipes = 2 + static_cast<int>(r.next() % 2);
  for (int i = 0; i < pipes; ++i) {
    Cylinder p;
    const double z = D + r.uniform(0.45, 1.2);
    p.base = Vec3(c.x() + r.uniform(-0.4, 0.6) * z, floor_y, z);
    const double lean_z = r.uniform(-0.1, 0.1);  // z before x: random.hpp says why
    const double lean_x = r.uniform(-0.25, 0.25);
    p.axis = Vec3(lean_x, -1, lean_z).normalized();
    p.radius = r.uniform(0.012, 0.05);
    p.length = floor_y + 1.5;
    p.material = make_material(Material::Pattern::kUniform, r.uniform(0.1, 0.95), 0, 1);
    p.material.specular = r.uniform(0.0, 0.4);
    scene.cylinders.push_back(p);
  }
  // Bars: a fence rail or a shelf edge, thin boxes across the view.
  const int bars = 2 + static_cast<int>(r.next() % 2);
  for (int i = 0; i < bars; ++i) {
    Box b;
    const double z = D + r.uniform(0.4, 1.0);
    const double y = c.y() + r.uniform(-0.3, 0.3) * z;  // y before x: random.hpp says why
    const double x = c.x() + r.uniform(-0.3, 0.4) * z;
    b.center = Vec3(x, y, z);
    const double thickness = r.uniform(0.008, 0.025);
    const double length = r.uniform(0.4, 1.0);
    b.half = Vec3(length, thickness, 0.02);
    const double yaw = r.uniform(-0.3, 0.3);
    const double roll = r.uniform(-0.5, 0.5);
    b.axes = rotation_z(roll) * rotation_y(yaw);
    b.material = make_material(Material::Pattern::kUniform, (r.next() & 1) ? r.uniform(0.05, 0.2) : r.uniform(0.75, 0.95), 0, 1);
    scene.boxes.push_back(b);
  }
  return scene;
}

}  // namespace render
}  // namespace moccd
