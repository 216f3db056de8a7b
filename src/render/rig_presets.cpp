#include "render/rig_presets.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

namespace moccd {
namespace render {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Mat3 small_rotation(double rx, double ry, double rz) {
  const Eigen::AngleAxisd x(rx, Vec3::UnitX()), y(ry, Vec3::UnitY()), z(rz, Vec3::UnitZ());
  return (z * y * x).toRotationMatrix();
}

struct CameraPlacement {
  Vec3 centre;         // in the rig (world) frame: x right, y down, z forward
  Vec3 toe;            // nominal rotation (rad) about x, y, z of the camera
};

}  // namespace

bool make_rig(const std::string& name, std::uint64_t seed, RigPreset* preset, std::string& error,
              double scale) {
  if (!(scale >= 0.1 && scale <= 2.0)) {
    error = "rig scale must be in [0.1, 2]";
    return false;
  }
  Random random(hash_key(seed, 0x716));
  int count = 3;
  double baseline = 0.10;
  double converge = 0.0;
  bool distortion = true;
  if (name == "digiclops") {
  } else if (name == "stereo") {
    count = 2;
  } else if (name == "mono") {
    count = 1;
  } else if (name == "wide") {
    baseline = 0.25;
    converge = 3.0 * kDeg;
  } else if (name == "pinhole") {
    distortion = false;
  } else {
    error = "unknown rig '" + name + "' (digiclops, stereo, mono, wide, pinhole)";
    return false;
  }
  // L-shape: reference at the corner, one to the right, one above (y is down).
  const CameraPlacement placement[3] = {
      {Vec3(0, 0, 0), Vec3(0, 0, 0)},
      {Vec3(baseline, 0, 0), Vec3(0, -converge, 0)},
      {Vec3(0, -baseline, 0), Vec3(-converge, 0, 0)},
  };
  // The rig frame is the world frame, centred between the cameras so that no camera has the
  // identity pose (a convention error would not hide behind it).
  const Vec3 rig_centre(baseline / 3, -baseline / 3, 0);
  preset->rig = Rig{};
  preset->rig.camera_count = count;
  for (int c = 0; c < count; ++c) {
    CameraIntrinsics in;
    in.width = static_cast<int>(std::lround(640 * scale));
    in.height = static_cast<int>(std::lround(480 * scale));
    // A 3.8 mm lens on 7.4 um pixels: about 515 px, 64 degrees across.
    in.fx = 515.0 * (1 + 0.006 * random.normal());
    in.fy = in.fx * (1 + 0.002 * random.normal());
    in.cx = 319.5 + 4.0 * random.normal();
    in.cy = 239.5 + 4.0 * random.normal();
    if (distortion) {
      in.k1 = -0.245 + 0.012 * random.normal();
      in.k2 = 0.085 + 0.008 * random.normal();
      in.k3 = -0.012 + 0.002 * random.normal();
      in.p1 = 0.0006 * random.normal();
      in.p2 = 0.0006 * random.normal();
    }
    // Mounting tolerance: a few tenths of a degree and a millimetre or two.
    const Vec3 toe = placement[c].toe + 0.35 * kDeg * normal_vector_zyx(random);
    const Vec3 centre = placement[c].centre - rig_centre + 0.0015 * normal_vector_zyx(random);
    const Mat3 R_world_cam = small_rotation(toe.x(), toe.y(), toe.z());
    Mat4 T = Mat4::Identity();
    T.block<3, 3>(0, 0) = R_world_cam.transpose();
    T.block<3, 1>(0, 3) = -R_world_cam.transpose() * centre;
    // Scaling keeps the field of view: pixel centres at (i + 0.5) scale - 0.5.
    in.fx *= scale;
    in.fy *= scale;
    in.cx = (in.cx + 0.5) * scale - 0.5;
    in.cy = (in.cy + 0.5) * scale - 0.5;
    Message message;
    if (!ok(preset->rig.cameras[c].init(in, T, message))) {
      error = std::string("rig camera ") + std::to_string(c) + ": " + message.c_str();
      return false;
    }
    std::snprintf(preset->rig.names[c], sizeof preset->rig.names[c], "cam%d", c);
    preset->response[c].gain = 1.0 + 0.035 * random.normal();
    preset->response[c].offset = 4.0 + 1.5 * random.normal();
    preset->response[c].vignetting = 0.18 + 0.03 * random.normal();
  }
  return true;
}

}  // namespace render
}  // namespace moccd
