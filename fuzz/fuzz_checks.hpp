// What every calibration reader must guarantee, checked after each fuzz input: a failure says why;
// a success gives 1..kMaxCameras initialised cameras with positive sizes, finite intrinsics and a
// projection that yields finite pixels. A broken guarantee aborts, so the fuzzer reports it.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "moccd/rig.hpp"
#include "moccd/status.hpp"

namespace moccd {
namespace fuzz {

[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
  std::abort();
}

inline void check_rig_result(Status status, const Rig& rig, const std::string& error) {
  if (!ok(status)) {
    if (error.empty()) broken("a failed read gave no message");
    return;
  }
  if (rig.camera_count < 1 || rig.camera_count > capacity::kMaxCameras) broken("camera count");
  for (int c = 0; c < rig.camera_count; ++c) {
    const Camera& camera = rig.cameras[c];
    const CameraIntrinsics& in = camera.intrinsics();
    if (!camera.initialised()) broken("a camera is not initialised");
    if (in.width < 1 || in.height < 1) broken("image size");
    const Real values[] = {in.fx, in.fy, in.cx, in.cy, in.k1, in.k2, in.p1, in.p2, in.k3};
    for (Real v : values) {
      if (!std::isfinite(v)) broken("intrinsics not finite");
    }
    if (std::memchr(rig.names[c], '\0', sizeof rig.names[c]) == nullptr) broken("name unterminated");
    // A point one metre in front of the camera, and the ray back through its pixel.
    const Vec3 ahead = camera.R().transpose() * (Vec3(0, 0, 1) - camera.t());
    Vec2 pixel;
    if (camera.project(ahead, &pixel) == Projection::kOk) {
      if (!pixel.allFinite()) broken("projection gave a non-finite pixel");
      Vec3 ray;
      if (camera.pixel_to_ray(pixel, &ray) && !ray.allFinite()) broken("ray not finite");
    }
  }
}

}  // namespace fuzz
}  // namespace moccd
