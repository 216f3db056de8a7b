// Rig files: rig.yaml read, written and read back exactly; OpenCV FileStorage and Kalibr camchain
// imports on files in their tools' layout; and every kind of bad file, whose error must name the
// file, the key and what is wrong.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "moccd/io/rig_io.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;

namespace {

const char* const kRig = R"(version: 1
cameras:
  - name: cam0
    resolution: [640, 480]
    intrinsics: [500.0, 510.0, 319.5, 239.5]
    distortion: [-0.25, 0.08, 0.001, -0.0005, -0.01]
    T_cam_world: [1, 0, 0, 0,
                  0, 1, 0, 0,
                  0, 0, 1, 0,
                  0, 0, 0, 1]
  - name: cam1
    resolution: [1280, 1024]
    intrinsics: [900.0, 900.0, 640.0, 512.0]
    distortion: [0.0, 0.0, 0.0, 0.0, 0.0]
    T_cam_world: [0, -1, 0, 0.1,
                  1, 0, 0, -0.2,
                  0, 0, 1, 1.5,
                  0, 0, 0, 1]
)";

// The same camera block with one line replaced, for the error cases.
std::string rig_with(const std::string& from, const std::string& to) {
  std::string text = kRig;
  const std::size_t at = text.find(from);
  CHECK_TEXT(at != std::string::npos, from.c_str());
  return text.replace(at, from.size(), to);
}

const char* const kOpenCv = R"(%YAML:1.0
---
calibration_time: "Sat 12 Dec 2026"
nframes: 2
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.3591573396163199e+02, 0., 3.4228315473308373e+02, 0.,
       5.3591573396163199e+02, 2.3557082909788173e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -2.6637260909660682e-01, -3.8588898922304653e-02,
       1.7831947042852964e-03, -2.8122100441115472e-04,
       2.3839153080878486e-01 ]
extrinsic_parameters: !!opencv-matrix
   rows: 2
   cols: 6
   dt: d
   data: [ 0., 0., 1.5707963267948966, 0.1, 0.2, 0.5,
       0.1, 0.2, 0.3, 0., 0., 1. ]
)";

std::string opencv_with(const std::string& from, const std::string& to) {
  std::string text = kOpenCv;
  const std::size_t at = text.find(from);
  CHECK_TEXT(at != std::string::npos, from.c_str());
  return text.replace(at, from.size(), to);
}

// Kalibr's camchain layout (as kalibr_calibrate_cameras writes it).
const char* const kKalibr = R"(cam0:
  cam_overlaps: [1, 2]
  camera_model: pinhole
  distortion_coeffs: [-0.28, 0.07, 0.0002, -0.0001]
  distortion_model: radtan
  intrinsics: [461.6, 460.3, 366.2, 249.0]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
  - [0.0, -1.0, 0.0, 0.11]
  - [1.0, 0.0, 0.0, 0.002]
  - [0.0, 0.0, 1.0, 0.0005]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0, 2]
  camera_model: pinhole
  distortion_coeffs: [-0.27, 0.066, -0.0003, 0.00002]
  distortion_model: radtan
  intrinsics: [460.1, 458.7, 379.3, 256.2]
  resolution: [752, 480]
  rostopic: /cam1/image_raw
cam2:
  T_cn_cnm1:
  - [1.0, 0.0, 0.0, -0.05]
  - [0.0, 0.0, -1.0, 0.0]
  - [0.0, 1.0, 0.0, 0.3]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]
  distortion_model: none
  intrinsics: [600.0, 600.0, 376.0, 240.0]
  resolution: [752, 480]
  rostopic: /cam2/image_raw
)";

// yaml-cpp builds its scanner's tables on first use and keeps them: done once before any test
// runs, so CppUTest's leak detector (which watches each test) does not report them.
const bool kYamlWarmedUp = [] {
  const char* const documents[] = {kRig, kKalibr, kOpenCv + 10, "a: [1, {b: \"c\"}]\n- x", "x: .nan", "x: abc"};
  int parsed = 0;
  for (const char* text : documents) {
    try {
      const YAML::Node root = YAML::Load(text);
      parsed += root["x"].IsDefined() && root["x"].as<double>() != 0 ? 1 : 0;
      parsed += root["x"].IsDefined() && root["x"].as<long>() != 0 ? 1 : 0;
    } catch (const YAML::Exception&) {
      ++parsed;
    }
  }
  return parsed > 0;
}();

std::string kalibr_with(const std::string& from, const std::string& to) {
  std::string text = kKalibr;
  const std::size_t at = text.find(from);
  CHECK_TEXT(at != std::string::npos, from.c_str());
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_GROUP(RigIo) {
  std::string dir;
  void setup() override {
    char pattern[] = "/tmp/moccd_rig_io_XXXXXX";
    CHECK(mkdtemp(pattern) != nullptr);
    dir = pattern;
  }
  void teardown() override { std::filesystem::remove_all(dir); }

  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // Loads `text` as rig.yaml and expects `status` and an error "<path>: <key_and_what>...".
  void expect_rig_error(const std::string& text, Status status, const std::string& key_and_what) {
    const std::string path = write("rig.yaml", text);
    Rig rig;
    std::string error;
    CHECK_TEXT(load_rig(path, rig, error) == status, error.c_str());
    STRCMP_CONTAINS((path + ": " + key_and_what).c_str(), error.c_str());
    LONGS_EQUAL(0, rig.camera_count);
  }

  void expect_opencv_error(const std::string& text, Status status, const std::string& key_and_what,
                           int board_view = -1) {
    const std::string path = write("left.yml", text);
    Rig rig;
    std::string error;
    OpenCvImportOptions options;
    options.board_view = board_view;
    CHECK_TEXT(import_opencv_calibration(path, rig, error, options) == status, error.c_str());
    STRCMP_CONTAINS((path + ": " + key_and_what).c_str(), error.c_str());
    LONGS_EQUAL(0, rig.camera_count);
  }

  void expect_kalibr_error(const std::string& text, Status status, const std::string& key_and_what) {
    const std::string path = write("camchain.yaml", text);
    Rig rig;
    std::string error;
    CHECK_TEXT(import_kalibr_camchain(path, rig, error) == status, error.c_str());
    STRCMP_CONTAINS((path + ": " + key_and_what).c_str(), error.c_str());
    LONGS_EQUAL(0, rig.camera_count);
  }
};

TEST(RigIo, LoadsTheDocumentedFormat) {
  CHECK(kYamlWarmedUp);
  Rig rig;
  std::string error;
  CHECK_TEXT(ok(load_rig(write("rig.yaml", kRig), rig, error)), error.c_str());
  LONGS_EQUAL(2, rig.camera_count);
  STRCMP_EQUAL("cam0", rig.names[0]);
  STRCMP_EQUAL("cam1", rig.names[1]);
  const CameraIntrinsics& a = rig.cameras[0].intrinsics();
  LONGS_EQUAL(640, a.width);
  LONGS_EQUAL(480, a.height);
  DOUBLES_EQUAL(500, a.fx, 0);
  DOUBLES_EQUAL(510, a.fy, 0);
  DOUBLES_EQUAL(319.5, a.cx, 0);
  DOUBLES_EQUAL(239.5, a.cy, 0);
  DOUBLES_EQUAL(-0.25, a.k1, 0);
  DOUBLES_EQUAL(0.08, a.k2, 0);
  DOUBLES_EQUAL(0.001, a.p1, 0);
  DOUBLES_EQUAL(-0.0005, a.p2, 0);
  DOUBLES_EQUAL(-0.01, a.k3, 0);
  // Row-major T_cam_world.
  const Mat4& T = rig.cameras[1].T_cam_world();
  DOUBLES_EQUAL(-1, T(0, 1), 0);
  DOUBLES_EQUAL(1, T(1, 0), 0);
  DOUBLES_EQUAL(0.1, T(0, 3), 0);
  DOUBLES_EQUAL(-0.2, T(1, 3), 0);
  DOUBLES_EQUAL(1.5, T(2, 3), 0);
  LONGS_EQUAL(1, rig.find("cam1"));
  LONGS_EQUAL(-1, rig.find("cam7"));
}

TEST(RigIo, SaveThenLoadGivesTheSameDoubles) {
  // Awkward doubles: thirds, a random rotation, tiny distortion terms.
  Rig rig;
  Message message;
  CameraIntrinsics in;
  in.width = 1280;
  in.height = 1024;
  in.fx = 1000.0 / 3;
  in.fy = 2000.0 / 7;
  in.cx = 639.123456789012345;
  in.cy = 511.98765432109876;
  in.k1 = -1.0 / 3;
  in.k2 = 1e-17;
  in.p1 = -2.5e-300;
  in.p2 = 0.1;
  in.k3 = 4.0 / 9;
  const Eigen::Quaternion<Real> q = Eigen::Quaternion<Real>(0.3, -0.5, 0.7, 0.1).normalized();
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = q.toRotationMatrix();
  T.topRightCorner<3, 1>() = Vec3(1.0 / 3, -2.0 / 3, std::sqrt(2.0));
  for (int i = 0; i < 3; ++i) {
    CHECK(ok(rig.cameras[i].init(in, T, message)));
    std::snprintf(rig.names[i], sizeof rig.names[i], "camera_%d", i);
    in.fx *= 1.1;
  }
  rig.camera_count = 3;
  std::string error;
  const std::string path = dir + "/saved.yaml";
  CHECK_TEXT(ok(save_rig(path, rig, error)), error.c_str());
  Rig back;
  CHECK_TEXT(ok(load_rig(path, back, error)), error.c_str());
  LONGS_EQUAL(3, back.camera_count);
  for (int i = 0; i < 3; ++i) {
    STRCMP_EQUAL(rig.names[i], back.names[i]);
    const CameraIntrinsics& a = rig.cameras[i].intrinsics();
    const CameraIntrinsics& b = back.cameras[i].intrinsics();
    CHECK(a.width == b.width && a.height == b.height);
    CHECK(a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy);
    CHECK(a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 && a.p2 == b.p2 && a.k3 == b.k3);
    CHECK(rig.cameras[i].T_cam_world() == back.cameras[i].T_cam_world());
  }
}

TEST(RigIo, SaveRefusesWhatItCannotWrite) {
  Rig rig;
  std::string error;
  CHECK(save_rig(dir + "/empty.yaml", rig, error) == Status::kInvalidArgument);
  rig.camera_count = 1;  // a camera that was never initialised
  std::snprintf(rig.names[0], sizeof rig.names[0], "cam0");
  CHECK(save_rig(dir + "/x.yaml", rig, error) == Status::kInvalidArgument);
  STRCMP_CONTAINS("cameras[0]: camera is not initialised", error.c_str());
  Rig loaded;
  CHECK(ok(load_rig(write("rig.yaml", kRig), loaded, error)));
  CHECK(save_rig(dir + "/no/such/dir/rig.yaml", loaded, error) == Status::kIoError);
  STRCMP_CONTAINS("no/such/dir/rig.yaml: cannot open for writing", error.c_str());
}

TEST(RigIo, UnreadableAndOversizedFiles) {
  Rig rig;
  std::string error;
  CHECK(load_rig(dir + "/missing.yaml", rig, error) == Status::kIoError);
  STRCMP_CONTAINS("missing.yaml: cannot read the file", error.c_str());
  CHECK(load_rig(dir, rig, error) == Status::kIoError);
  STRCMP_CONTAINS(": not a regular file", error.c_str());
  const std::string big = write("big.yaml", std::string(kRig) + "# " + std::string(kMaxRigFileBytes, 'x') + "\n");
  CHECK(load_rig(big, rig, error) == Status::kIoError);
  STRCMP_CONTAINS("big.yaml: file of", error.c_str());
  STRCMP_CONTAINS("larger than the limit", error.c_str());
  const std::string unreadable = write("locked.yaml", kRig);
  std::filesystem::permissions(unreadable, std::filesystem::perms::none);
  if (access(unreadable.c_str(), R_OK) != 0) {  // root reads anything: then this case cannot happen
    CHECK(load_rig(unreadable, rig, error) == Status::kIoError);
    STRCMP_CONTAINS("locked.yaml: cannot open the file", error.c_str());
  }
  CHECK(import_opencv_calibration(dir + "/missing.yml", rig, error) == Status::kIoError);
  CHECK(import_kalibr_camchain(big, rig, error) == Status::kIoError);
  LONGS_EQUAL(0, rig.camera_count);
}

TEST(RigIo, RigYamlErrorsNameFileKeyAndProblem) {
  expect_rig_error("version: 1\ncameras: [ {name: a, ", Status::kFormatError, "not valid YAML: line ");
  expect_rig_error("- 1\n- 2\n", Status::kFormatError, "the document is not a map");
  expect_rig_error(rig_with("version: 1\n", ""), Status::kFormatError, "version: missing");
  expect_rig_error(rig_with("version: 1", "version: 2"), Status::kUnsupported, "version: version 2 is not supported");
  expect_rig_error(rig_with("version: 1", "version: one"), Status::kFormatError, "version: 'one' is not an integer");
  expect_rig_error("version: 1\n", Status::kFormatError, "cameras: missing");
  expect_rig_error("version: 1\ncameras: []\n", Status::kFormatError, "cameras: expected a list of at least one");
  const std::string block = std::string(kRig).substr(std::string(kRig).find("  - name: cam1"));
  std::string four = kRig;
  four += block;
  four += block;
  expect_rig_error(four, Status::kFormatError, "cameras: 4 cameras, this build holds at most 3");
  expect_rig_error(rig_with("  - name: cam0\n", "  - label: cam0\n"), Status::kFormatError,
                   "cameras[0].name: missing");
  expect_rig_error(rig_with("    resolution: [640, 480]\n", ""), Status::kFormatError,
                   "cameras[0].resolution: missing");
  expect_rig_error(rig_with("[640, 480]", "[640.5, 480]"), Status::kFormatError,
                   "cameras[0].resolution[0]: '640.5' is not an integer");
  expect_rig_error(rig_with("[640, 480]", "[640]"), Status::kFormatError,
                   "cameras[0].resolution: expected [width, height]");
  expect_rig_error(rig_with("[640, 480]", "[0, 480]"), Status::kFormatError,
                   "cameras[0].resolution: 0x480 is outside");
  expect_rig_error(rig_with("[1280, 1024]", "[4096, 1024]"), Status::kFormatError,
                   "cameras[1].resolution: 4096x1024 is outside");
  expect_rig_error(rig_with("    intrinsics: [500.0, 510.0, 319.5, 239.5]\n", ""), Status::kFormatError,
                   "cameras[0].intrinsics: missing");
  expect_rig_error(rig_with("[500.0, 510.0, 319.5, 239.5]", "[500.0, 510.0, 319.5]"), Status::kFormatError,
                   "cameras[0].intrinsics: expected 4 numbers, got 3");
  expect_rig_error(rig_with("[500.0, 510.0, 319.5, 239.5]", "500.0"), Status::kFormatError,
                   "cameras[0].intrinsics: expected a list of 4 numbers");
  expect_rig_error(rig_with("[500.0, 510.0, 319.5, 239.5]", "[500.0, 510.0, .nan, 239.5]"), Status::kFormatError,
                   "cameras[0].intrinsics[2]: '.nan' is not a finite number");
  expect_rig_error(rig_with("[500.0, 510.0, 319.5, 239.5]", "[500.0, abc, 319.5, 239.5]"), Status::kFormatError,
                   "cameras[0].intrinsics[1]: 'abc' is not a number");
  expect_rig_error(rig_with("[500.0, 510.0, 319.5, 239.5]", "[-500.0, 510.0, 319.5, 239.5]"), Status::kFormatError,
                   "cameras[0].intrinsics: focal lengths must be positive");
  expect_rig_error(rig_with("    distortion: [-0.25, 0.08, 0.001, -0.0005, -0.01]\n", ""), Status::kFormatError,
                   "cameras[0].distortion: missing");
  expect_rig_error(rig_with("[-0.25, 0.08, 0.001, -0.0005, -0.01]", "[-0.25, 0.08, 0.001, -0.0005]"),
                   Status::kFormatError, "cameras[0].distortion: expected 5 numbers, got 4");
  expect_rig_error(rig_with("[-0.25, 0.08, 0.001, -0.0005, -0.01]", "[-0.25, .inf, 0.001, -0.0005, -0.01]"),
                   Status::kFormatError, "cameras[0].distortion[1]: '.inf' is not a finite number");
  expect_rig_error(rig_with("                  0, 0, 1, 1.5,\n", ""), Status::kFormatError,
                   "cameras[1].T_cam_world: expected 16 numbers, got 12");
  expect_rig_error(rig_with("0, 0, 1, 1.5,", "0, 0, 2, 1.5,"), Status::kFormatError,
                   "cameras[1].T_cam_world: the upper-left 3x3 block is not a rotation");
  expect_rig_error(rig_with("0, 0, 1, 1.5,", "0, 0, -1, 1.5,"), Status::kFormatError,
                   "cameras[1].T_cam_world: the upper-left 3x3 block is not a rotation (|R^T R - I| = 0, det = -1)");
  expect_rig_error(rig_with("0, 0, 1, 1.5,\n                  0, 0, 0, 1]", "0, 0, 1, 1.5,\n                  0, 0, 1, 1]"),
                   Status::kFormatError, "cameras[1].T_cam_world: last row is not 0 0 0 1");
  expect_rig_error(rig_with("name: cam1", "name: cam0"), Status::kFormatError,
                   "cameras[1]: camera name 'cam0' appears twice");
  expect_rig_error(rig_with("name: cam1", "name: \"cam 1\""), Status::kFormatError,
                   "cameras[1]: camera name 'cam 1' may hold only");
  expect_rig_error(rig_with("name: cam1", "name: a_camera_name_of_more_than_31_chars"), Status::kFormatError,
                   "cameras[1]: camera name 'a_camera_name_of_more_than_31_chars' must have 1 to 31");
}

TEST(RigIo, ImportsOpenCvFileStorage) {
  Rig rig;
  std::string error;
  const std::string path = write("left.yml", kOpenCv);
  CHECK_TEXT(ok(import_opencv_calibration(path, rig, error)), error.c_str());
  LONGS_EQUAL(1, rig.camera_count);
  STRCMP_EQUAL("cam0", rig.names[0]);
  const CameraIntrinsics& in = rig.cameras[0].intrinsics();
  LONGS_EQUAL(640, in.width);
  LONGS_EQUAL(480, in.height);
  DOUBLES_EQUAL(5.3591573396163199e+02, in.fx, 0);
  DOUBLES_EQUAL(2.3557082909788173e+02, in.cy, 0);
  DOUBLES_EQUAL(-2.6637260909660682e-01, in.k1, 0);
  DOUBLES_EQUAL(-2.8122100441115472e-04, in.p2, 0);
  DOUBLES_EQUAL(2.3839153080878486e-01, in.k3, 0);
  CHECK(rig.cameras[0].T_cam_world() == Mat4::Identity());
  // A second camera from the same file, its world frame the board of view 0: rvec (0, 0, pi/2)
  // is a quarter turn about z.
  OpenCvImportOptions options;
  options.name = "left";
  options.board_view = 0;
  CHECK_TEXT(ok(import_opencv_calibration(path, rig, error, options)), error.c_str());
  LONGS_EQUAL(2, rig.camera_count);
  STRCMP_EQUAL("left", rig.names[1]);
  Mat4 expected = Mat4::Identity();
  expected.topLeftCorner<3, 3>() << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  expected.topRightCorner<3, 1>() = Vec3(0.1, 0.2, 0.5);
  CHECK((rig.cameras[1].T_cam_world() - expected).norm() < 1e-15);
  // Four coefficients mean k3 = 0; eight with zero rational terms are accepted.
  Rig four;
  CHECK(ok(import_opencv_calibration(
      write("four.yml", opencv_with("   rows: 5\n   cols: 1\n   dt: d\n   data: [ -2.6637260909660682e-01, "
                                    "-3.8588898922304653e-02,\n       1.7831947042852964e-03, -2.8122100441115472e-04,\n"
                                    "       2.3839153080878486e-01 ]",
                                    "   rows: 1\n   cols: 4\n   dt: d\n   data: [ -0.2, 0.05, 0.001, 0.002 ]")),
      four, error)));
  DOUBLES_EQUAL(0.0, four.cameras[0].intrinsics().k3, 0);
  DOUBLES_EQUAL(0.002, four.cameras[0].intrinsics().p2, 0);
  Rig eight;
  CHECK_TEXT(ok(import_opencv_calibration(
                 write("eight.yml", opencv_with("2.3839153080878486e-01 ]", "2.3839153080878486e-01, 0, 0, 0 ]")
                                        .replace(std::string(kOpenCv).find("rows: 5"), 7, "rows: 8")),
                 eight, error)),
             error.c_str());
}

TEST(RigIo, OpenCvErrorsNameFileKeyAndProblem) {
  expect_opencv_error(opencv_with("image_width: 640\n", ""), Status::kFormatError, "image_width: missing");
  expect_opencv_error(opencv_with("image_height: 480", "image_height: 4800"), Status::kFormatError,
                      "image_width/image_height: 640x4800 is outside");
  expect_opencv_error(opencv_with("camera_matrix:", "intrinsic_matrix:"), Status::kFormatError,
                      "camera_matrix: missing");
  expect_opencv_error(opencv_with("   rows: 3\n   cols: 3", "   rows: 3\n   cols: 2"), Status::kFormatError,
                      "camera_matrix.data: holds 9 numbers for a 3x2 matrix");
  expect_opencv_error(opencv_with("   rows: 3\n   cols: 3", "   cols: 3"), Status::kFormatError,
                      "camera_matrix.rows: missing");
  expect_opencv_error(opencv_with("5.3591573396163199e+02, 0., 3.4", "5.3591573396163199e+02, 2., 3.4"),
                      Status::kUnsupported, "camera_matrix: expected [fx 0 cx; 0 fy cy; 0 0 1]");
  expect_opencv_error(opencv_with("[ 5.3591573396163199e+02, 0.", "[ -5.3591573396163199e+02, 0."),
                      Status::kFormatError, "camera_matrix: focal lengths must be positive");
  expect_opencv_error(opencv_with("0., 0., 1. ]", "0., 0., .nan ]"), Status::kFormatError,
                      "camera_matrix.data[8]: '.nan' is not a finite number");
  expect_opencv_error(opencv_with("distortion_coefficients:", "dist_coeffs:"), Status::kFormatError,
                      "distortion_coefficients: missing");
  expect_opencv_error(opencv_with("   rows: 5\n   cols: 1", "   rows: 3\n   cols: 1"), Status::kFormatError,
                      "distortion_coefficients.data: holds 5 numbers for a 3x1 matrix");
  expect_opencv_error(opencv_with("2.3839153080878486e-01 ]", "2.3839153080878486e-01, 0.01, 0, 0 ]")
                          .replace(std::string(kOpenCv).find("rows: 5"), 7, "rows: 8"),
                      Status::kUnsupported, "distortion_coefficients: coefficient 5 is not zero");
  expect_opencv_error(kOpenCv, Status::kInvalidArgument, "extrinsic_parameters: board view 2 requested, the file has 2",
                      2);
  expect_opencv_error(opencv_with("   rows: 2\n   cols: 6", "   rows: 3\n   cols: 4"), Status::kFormatError,
                      "extrinsic_parameters: expected 6 columns", 0);
  expect_opencv_error(std::string(kOpenCv).substr(0, std::string(kOpenCv).find("extrinsic_parameters")),
                      Status::kFormatError, "extrinsic_parameters: missing", 0);
  expect_opencv_error("%YAML:1.0\n---\nimage_width: [\n", Status::kFormatError, "not valid YAML: line 4: end of sequence flow not found");
}

TEST(RigIo, ImportsKalibrCamchain) {
  Rig rig;
  std::string error;
  CHECK_TEXT(ok(import_kalibr_camchain(write("camchain.yaml", kKalibr), rig, error)), error.c_str());
  LONGS_EQUAL(3, rig.camera_count);
  STRCMP_EQUAL("cam2", rig.names[2]);
  const CameraIntrinsics& in = rig.cameras[1].intrinsics();
  LONGS_EQUAL(752, in.width);
  DOUBLES_EQUAL(460.1, in.fx, 0);
  DOUBLES_EQUAL(458.7, in.fy, 0);
  DOUBLES_EQUAL(379.3, in.cx, 0);
  DOUBLES_EQUAL(256.2, in.cy, 0);
  DOUBLES_EQUAL(-0.27, in.k1, 0);
  DOUBLES_EQUAL(0.066, in.k2, 0);
  DOUBLES_EQUAL(-0.0003, in.p1, 0);
  DOUBLES_EQUAL(0.00002, in.p2, 0);
  DOUBLES_EQUAL(0, in.k3, 0);
  DOUBLES_EQUAL(0, rig.cameras[2].intrinsics().k1, 0);  // distortion_model none
  // Camera 0 is the world; each later camera chains onto the previous one.
  CHECK(rig.cameras[0].T_cam_world() == Mat4::Identity());
  Mat4 T10, T21;
  T10 << 0, -1, 0, 0.11, 1, 0, 0, 0.002, 0, 0, 1, 0.0005, 0, 0, 0, 1;
  T21 << 1, 0, 0, -0.05, 0, 0, -1, 0, 0, 1, 0, 0.3, 0, 0, 0, 1;
  CHECK((rig.cameras[1].T_cam_world() - T10).norm() == 0);
  CHECK((rig.cameras[2].T_cam_world() - T21 * T10).norm() < 1e-16);
  // A point seen by camera 2 lands where the chain says.
  const Vec3 X(0.2, -0.1, 1.4);
  const Vec3 in_cam2 = (T21 * T10 * X.homogeneous()).head<3>();
  const Camera& c2 = rig.cameras[2];
  CHECK((c2.R() * X + c2.t() - in_cam2).norm() < 1e-15);
  // Told where camera 0 is, the whole chain moves with it.
  KalibrImportOptions options;
  options.T_cam0_world.topLeftCorner<3, 3>() << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  options.T_cam0_world.topRightCorner<3, 1>() = Vec3(0.5, -0.2, 2.0);
  Rig placed;
  CHECK_TEXT(ok(import_kalibr_camchain(write("camchain.yaml", kKalibr), placed, error, options)), error.c_str());
  CHECK(placed.cameras[0].T_cam_world() == options.T_cam0_world);
  CHECK((placed.cameras[2].T_cam_world() - T21 * T10 * options.T_cam0_world).norm() < 1e-15);
}

TEST(RigIo, KalibrErrorsNameFileKeyAndProblem) {
  expect_kalibr_error("cam1:\n  camera_model: pinhole\n", Status::kFormatError, "cam0: missing");
  expect_kalibr_error(kalibr_with("camera_model: pinhole\n  distortion_coeffs: [-0.28", "camera_model: omni\n  distortion_coeffs: [-0.28"),
                      Status::kUnsupported, "cam0.camera_model: 'omni' is not supported");
  expect_kalibr_error(kalibr_with("distortion_model: radtan\n  intrinsics: [460.1", "distortion_model: equidistant\n  intrinsics: [460.1"),
                      Status::kUnsupported, "cam1.distortion_model: 'equidistant' is not supported");
  expect_kalibr_error(kalibr_with("[461.6, 460.3, 366.2, 249.0]", "[461.6, 460.3, 366.2]"), Status::kFormatError,
                      "cam0.intrinsics: expected 4 numbers, got 3");
  expect_kalibr_error(kalibr_with("[461.6, 460.3, 366.2, 249.0]", "[461.6, -460.3, 366.2, 249.0]"),
                      Status::kFormatError, "cam0.intrinsics: focal lengths must be positive");
  expect_kalibr_error(kalibr_with("[-0.28, 0.07, 0.0002, -0.0001]", "[-0.28, 0.07, 0.0002]"), Status::kFormatError,
                      "cam0.distortion_coeffs: expected 4 numbers, got 3");
  expect_kalibr_error(kalibr_with("  resolution: [752, 480]\n  rostopic: /cam0", "  rostopic: /cam0"),
                      Status::kFormatError, "cam0.resolution: missing");
  expect_kalibr_error(kalibr_with("  - [0.0, -1.0, 0.0, 0.11]\n", "  - [0.0, -1.0, 0.0, 0.11, 4]\n"),
                      Status::kFormatError, "cam1.T_cn_cnm1[0]: expected 4 numbers, got 5");
  expect_kalibr_error(kalibr_with("  - [0.0, -1.0, 0.0, 0.11]\n", "  - [0.0, -1.1, 0.0, 0.11]\n"),
                      Status::kFormatError, "cam1.T_cn_cnm1: the upper-left 3x3 block is not a rotation");
  expect_kalibr_error(kalibr_with("  - [0.0, 1.0, 0.0, 0.3]\n", "  - [0.0, 1.0, 0.0, .inf]\n"),
                      Status::kFormatError, "cam2.T_cn_cnm1[2][3]: '.inf' is not a finite number");
  const std::string text = kKalibr;
  const std::size_t cam2 = text.find("cam2:");
  expect_kalibr_error(text.substr(0, cam2) + "cam2:\n  camera_model: pinhole\n" + text.substr(text.find("  distortion_coeffs: [0.0")),
                      Status::kFormatError, "cam2.T_cn_cnm1: missing");
  const std::string four = text + "cam3:\n" + text.substr(text.find("  T_cn_cnm1:", cam2));
  expect_kalibr_error(four, Status::kFormatError, "cam3: too many cameras");
}
