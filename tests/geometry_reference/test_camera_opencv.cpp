// The camera model against OpenCV's cv::projectPoints, which nobody here wrote: pixels and the
// Jacobian (OpenCV returns d pixel / d tvec = d pixel / d X_cam, so d pixel / d X_world is that
// times R), on random cameras and poses and on Debian's real calibration with its 13 board poses.
#include <Eigen/Dense>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>
#include <vector>

#include "../geometry/geometry_fixtures.hpp"
#include "moccd/camera.hpp"
#include "moccd/io/rig_io.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

namespace {

const char* const kLeftIntrinsics = "/usr/share/doc/opencv-doc/examples/data/left_intrinsics.yml";

struct OpenCvProjection {
  Vec2 pixel;
  Mat23 d_pixel_d_world;
};

// Projects one world point with OpenCV for the camera (K, distortion, pose).
OpenCvProjection opencv_project(const CameraIntrinsics& in, const Mat4& T, const Vec3& X) {
  const cv::Matx33d K(in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << in.k1, in.k2, in.p1, in.p2, in.k3);
  cv::Matx33d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = T(r, c);
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  const cv::Vec3d tvec(T(0, 3), T(1, 3), T(2, 3));
  std::vector<cv::Point3d> object{cv::Point3d(X(0), X(1), X(2))};
  std::vector<cv::Point2d> image;
  cv::Mat jacobian;
  cv::projectPoints(object, rvec, tvec, K, dist, image, jacobian);
  OpenCvProjection out;
  out.pixel = Vec2(image[0].x, image[0].y);
  Mat23 d_pixel_d_cam;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c) d_pixel_d_cam(r, c) = jacobian.at<double>(r, 3 + c);
  out.d_pixel_d_world = d_pixel_d_cam * T.topLeftCorner<3, 3>();
  return out;
}

// Our camera from the same pose. OpenCV's Rodrigues round trip is not involved: the same R is used.
Camera make_camera(const CameraIntrinsics& in, const Mat4& T) {
  Camera camera;
  Message error;
  CHECK_TEXT(ok(camera.init(in, T, error)), error.c_str());
  return camera;
}

void check_against_opencv(const Camera& camera, const Vec3& X, Real pixel_tolerance, int* checked) {
  Vec2 pixel;
  Mat23 J;
  if (camera.project(X, &pixel, &J) != Projection::kOk) return;
  const OpenCvProjection reference = opencv_project(camera.intrinsics(), camera.T_cam_world(), X);
  CHECK((pixel - reference.pixel).norm() < pixel_tolerance);
  // Relative to the Jacobian's size (hundreds of px/m): both sides are analytic, so near rounding.
  CHECK((J - reference.d_pixel_d_world).norm() <= 1e-9 * (1 + J.norm()));
  ++*checked;
}

// OpenCV allocates some state once, on first use, and keeps it: done before any test runs, so
// CppUTest's leak detector (which watches each test) does not report it.
const bool kOpenCvWarmedUp = [] {
  CameraIntrinsics in;
  in.width = in.height = 2;
  in.fx = in.fy = 1;
  // yaml-cpp (behind our importer) and FileStorage likewise keep tables built on first use.
  static Rig rig;
  std::string error;
  const bool imported = ok(import_opencv_calibration(kLeftIntrinsics, rig, error));
  cv::FileStorage fs(kLeftIntrinsics, cv::FileStorage::READ);
  cv::Mat K;
  fs["camera_matrix"] >> K;
  return imported && opencv_project(in, Mat4::Identity(), Vec3(0, 0, 1)).pixel.allFinite();
}();

}  // namespace

TEST_GROUP(CameraAgainstOpenCv){};

TEST(CameraAgainstOpenCv, RandomCamerasAndPoses) {
  std::mt19937 rng(2024);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    CameraIntrinsics in;
    in.width = 1280;
    in.height = 1024;
    in.fx = uniform(rng, 300, 1500);
    in.fy = in.fx * uniform(rng, 0.95, 1.05);
    in.cx = uniform(rng, 600, 680);
    in.cy = uniform(rng, 480, 540);
    in.k1 = uniform(rng, -0.4, 0.2);
    in.k2 = uniform(rng, -0.2, 0.2);
    in.p1 = uniform(rng, -0.003, 0.003);
    in.p2 = uniform(rng, -0.003, 0.003);
    in.k3 = uniform(rng, -0.1, 0.3);
    const Mat4 T = pose(random_rotation(rng), Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)));
    const Camera camera = make_camera(in, T);
    for (int k = 0; k < 10; ++k) {
      // A point in front of the camera within about 45 degrees of the axis.
      const Vec3 X_cam(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, 1.2, 4));
      const Vec3 X_world = T.topLeftCorner<3, 3>().transpose() * (X_cam - T.topRightCorner<3, 1>());
      check_against_opencv(camera, X_world, 1e-9, &checked);
    }
  }
  CHECK(checked > 2000);
}

TEST(CameraAgainstOpenCv, RealCalibrationAndItsBoardPoses) {
  CHECK(kOpenCvWarmedUp);
  cv::FileStorage fs(kLeftIntrinsics, cv::FileStorage::READ);
  CHECK_TEXT(fs.isOpened(), kLeftIntrinsics);
  cv::Mat K, dist, extrinsics;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> dist;
  fs["extrinsic_parameters"] >> extrinsics;
  const CameraIntrinsics in = left_intrinsics();
  // The fixture's copy of the file's numbers is exact.
  DOUBLES_EQUAL(K.at<double>(0, 0), in.fx, 0);
  DOUBLES_EQUAL(K.at<double>(1, 1), in.fy, 0);
  DOUBLES_EQUAL(K.at<double>(0, 2), in.cx, 0);
  DOUBLES_EQUAL(K.at<double>(1, 2), in.cy, 0);
  DOUBLES_EQUAL(dist.at<double>(0), in.k1, 0);
  DOUBLES_EQUAL(dist.at<double>(1), in.k2, 0);
  DOUBLES_EQUAL(dist.at<double>(2), in.p1, 0);
  DOUBLES_EQUAL(dist.at<double>(3), in.p2, 0);
  DOUBLES_EQUAL(dist.at<double>(4), in.k3, 0);
  LONGS_EQUAL(13, extrinsics.rows);
  int checked = 0;
  for (int view = 0; view < extrinsics.rows; ++view) {
    const cv::Vec3d rvec(extrinsics.at<double>(view, 0), extrinsics.at<double>(view, 1), extrinsics.at<double>(view, 2));
    cv::Matx33d Rcv;
    cv::Rodrigues(rvec, Rcv);
    Mat3 R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = Rcv(r, c);
    const Vec3 t(extrinsics.at<double>(view, 3), extrinsics.at<double>(view, 4), extrinsics.at<double>(view, 5));
    const Camera camera = make_camera(in, pose(R, t));
    // The 9 x 6 inner corners of the 25 mm board, plus points well off the board.
    for (int row = -3; row < 9; ++row) {
      for (int col = -3; col < 12; ++col) {
        check_against_opencv(camera, Vec3(0.025 * col, 0.025 * row, 0), 1e-9, &checked);
      }
    }
  }
  CHECK(checked > 13 * 100);
}

TEST(CameraAgainstOpenCv, StrongDistortionFoldIsRejectedWhereOpenCvFoldsBack) {
  CameraIntrinsics in = vga_pinhole();
  in.k1 = 0.2;
  in.k3 = -3.0;
  const Camera camera = make_camera(in, Mat4::Identity());
  // OpenCV evaluates the raw polynomial: the point at normalised radius 0.8 lands inside the image.
  const Vec3 far_outside(0.8, 0, 1);
  const OpenCvProjection reference = opencv_project(in, Mat4::Identity(), far_outside);
  CHECK(camera.in_image(reference.pixel));
  Vec2 pixel;
  CHECK(camera.project(far_outside, &pixel) == Projection::kOutsideValidRadius);
  // Inside the valid radius both agree.
  int checked = 0;
  for (int i = 0; i <= 50; ++i) {
    const Real r = camera.valid_radius() * i / 51.0;
    check_against_opencv(camera, Vec3(r * 0.6, r * 0.8, 1), 1e-9, &checked);
  }
  LONGS_EQUAL(51, checked);
}

TEST(CameraAgainstOpenCv, ImportOfTheRealCalibrationFileMatchesFileStorage) {
  CHECK(kOpenCvWarmedUp);
  // The same file read by our importer and by OpenCV's own FileStorage; the board pose of a view
  // through our rvec conversion against cv::Rodrigues; projections through both.
  cv::FileStorage fs(kLeftIntrinsics, cv::FileStorage::READ);
  CHECK_TEXT(fs.isOpened(), kLeftIntrinsics);
  cv::Mat K, dist, extrinsics;
  int width = 0, height = 0;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> dist;
  fs["extrinsic_parameters"] >> extrinsics;
  fs["image_width"] >> width;
  fs["image_height"] >> height;
  Rig rig;
  std::string error;
  for (int view = 0; view < extrinsics.rows; ++view) {
    OpenCvImportOptions options;
    options.board_view = view;
    rig.camera_count = 0;
    CHECK_TEXT(ok(import_opencv_calibration(kLeftIntrinsics, rig, error, options)), error.c_str());
    const Camera& camera = rig.cameras[0];
    const CameraIntrinsics& in = camera.intrinsics();
    LONGS_EQUAL(width, in.width);
    LONGS_EQUAL(height, in.height);
    DOUBLES_EQUAL(K.at<double>(0, 0), in.fx, 0);
    DOUBLES_EQUAL(K.at<double>(1, 1), in.fy, 0);
    DOUBLES_EQUAL(K.at<double>(0, 2), in.cx, 0);
    DOUBLES_EQUAL(K.at<double>(1, 2), in.cy, 0);
    const double coefficients[5] = {in.k1, in.k2, in.p1, in.p2, in.k3};
    for (int i = 0; i < 5; ++i) DOUBLES_EQUAL(dist.at<double>(i), coefficients[i], 0);
    const cv::Vec3d rvec(extrinsics.at<double>(view, 0), extrinsics.at<double>(view, 1), extrinsics.at<double>(view, 2));
    cv::Matx33d R;
    cv::Rodrigues(rvec, R);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) DOUBLES_EQUAL(R(r, c), camera.R()(r, c), 1e-15);
      DOUBLES_EQUAL(extrinsics.at<double>(view, 3 + r), camera.t()(r), 0);
    }
  }
}
