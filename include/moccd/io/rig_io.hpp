// Rig calibration files, read and written at init only (yaml-cpp):
// - rig.yaml, the project's own format (dataset-format.md), read and written;
// - OpenCV FileStorage YAML (calibrate_camera output: camera_matrix, distortion_coefficients,
//   image_width, image_height, optionally extrinsic_parameters), imported;
// - Kalibr camchain.yaml (pinhole / radtan cameras chained by T_cn_cnm1), imported.
// Every error names the file, the key and what is wrong. Files larger than kMaxRigFileBytes are
// refused before parsing.
#pragma once

#include <cstddef>
#include <string>

#include "moccd/rig.hpp"
#include "moccd/status.hpp"

namespace moccd {

// Calibration files are a few kilobytes; a megabyte is a wrong file, not a calibration.
inline constexpr std::size_t kMaxRigFileBytes = 1 << 20;

// Reads rig.yaml. On failure the rig is left with camera_count 0.
Status load_rig(const std::string& path, Rig& rig, std::string& error);

// Writes rig.yaml with 17 significant digits, so load_rig reads back the same doubles.
Status save_rig(const std::string& path, const Rig& rig, std::string& error);

struct OpenCvImportOptions {
  // Name of the imported camera; empty: "cam<index>".
  std::string name;
  // calibrateCamera stores one board pose per view in extrinsic_parameters (rows of rvec, tvec,
  // i.e. T_cam_board). With board_view >= 0 that board defines the world frame and the camera
  // gets T_cam_world = T_cam_board of that view; with -1 the camera frame is the world frame.
  int board_view = -1;
};

// Appends the camera of an OpenCV FileStorage YAML file to the rig. Distortion vectors of 4 or 5
// coefficients are taken as (k1, k2, p1, p2[, k3]); longer ones (rational, thin prism, tilt
// models) only if their extra coefficients are all zero.
Status import_opencv_calibration(const std::string& path, Rig& rig, std::string& error,
                                 const OpenCvImportOptions& options = OpenCvImportOptions());

struct KalibrImportOptions {
  // Pose of camera 0 in the world: identity makes camera 0 the world frame.
  Mat4 T_cam0_world = Mat4::Identity();
};

// Replaces the rig by the cameras of a Kalibr camchain.yaml (cam0, cam1, ... in order). Camera 0
// has options.T_cam0_world (by default it defines the world frame); camera n's pose is T_cn_cnm1
// times camera n-1's. Only camera_model
// pinhole with distortion_model radtan (or none) is accepted: intrinsics [fu fv pu pv],
// distortion_coeffs [k1 k2 r1 r2] map to (k1, k2, p1, p2, k3 = 0), the pixel convention being
// OpenCV's (Kalibr projects as OpenCV does).
Status import_kalibr_camchain(const std::string& path, Rig& rig, std::string& error,
                              const KalibrImportOptions& options = KalibrImportOptions());

}  // namespace moccd
