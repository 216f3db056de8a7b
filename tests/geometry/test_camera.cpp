// The camera model: exact values on hand-computed cases, the Jacobian against central finite
// differences, pixel_to_ray as the inverse of project, validation at init, the valid radius of a
// strongly distorting lens, degenerate input without NaN, and no heap on the projection path.
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "geometry_fixtures.hpp"
#include "heap_counter.hpp"
#include "moccd/camera.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

namespace {

CameraIntrinsics pinhole() {
  CameraIntrinsics in;
  in.width = 640;
  in.height = 480;
  in.fx = 500;
  in.fy = 520;
  in.cx = 319.5;
  in.cy = 239.5;
  return in;
}

Camera make_camera(const CameraIntrinsics& in, const Mat4& T) {
  Camera camera;
  Message error;
  const Status status = camera.init(in, T, error);
  CHECK_TEXT(ok(status), error.c_str());
  return camera;
}

// A strongly distorting lens (|k3| of several units): r_d = r (1 + 0.2 r^2 - 3 r^6) peaks near
// r = 0.62 at r_d = 0.56, inside the image, whose corner is at normalised radius 0.8.
CameraIntrinsics strong_distortion() {
  CameraIntrinsics in = pinhole();
  in.fy = 500;
  in.k1 = 0.2;
  in.k3 = -3.0;
  return in;
}

}  // namespace

TEST_GROUP(Camera){};

TEST(Camera, PinholeProjectsByHand) {
  const Camera camera = make_camera(pinhole(), Mat4::Identity());
  Vec2 pixel;
  CHECK(camera.project(Vec3(0.2, -0.1, 2.0), &pixel) == Projection::kOk);
  DOUBLES_EQUAL(319.5 + 500 * 0.1, pixel(0), 1e-12);
  DOUBLES_EQUAL(239.5 - 520 * 0.05, pixel(1), 1e-12);
  CHECK(camera.center_world().isZero(0));
}

TEST(Camera, PoseMapsWorldToCamera) {
  // Camera 1 m behind the world origin along -z, rotated 90 degrees about the optical axis.
  Mat3 R;
  R << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  const Vec3 t(0, 0, 1);
  const Camera camera = make_camera(pinhole(), pose(R, t));
  CHECK((camera.center_world() - Vec3(0, 0, -1)).norm() < 1e-15);
  Vec2 pixel;
  // World (0.1, 0, 1): camera (0, -0.1, 2).
  CHECK(camera.project(Vec3(0.1, 0, 1), &pixel) == Projection::kOk);
  DOUBLES_EQUAL(319.5, pixel(0), 1e-12);
  DOUBLES_EQUAL(239.5 - 520 * 0.05, pixel(1), 1e-12);
}

TEST(Camera, DistortionByHand) {
  CameraIntrinsics in = pinhole();
  in.k1 = 0.1;
  in.k2 = -0.02;
  in.k3 = 0.003;
  in.p1 = 0.001;
  in.p2 = -0.002;
  const Camera camera = make_camera(in, Mat4::Identity());
  const Real x = 0.3, y = -0.2;
  const Real r2 = x * x + y * y;
  const Real radial = 1 + 0.1 * r2 - 0.02 * r2 * r2 + 0.003 * r2 * r2 * r2;
  const Real xd = x * radial + 2 * 0.001 * x * y - 0.002 * (r2 + 2 * x * x);
  const Real yd = y * radial + 0.001 * (r2 + 2 * y * y) + 2 * -0.002 * x * y;
  Vec2 pixel;
  CHECK(camera.project(Vec3(x, y, 1), &pixel) == Projection::kOk);
  DOUBLES_EQUAL(500 * xd + 319.5, pixel(0), 1e-11);
  DOUBLES_EQUAL(520 * yd + 239.5, pixel(1), 1e-11);
}

TEST(Camera, JacobianMatchesCentralDifferences) {
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 center(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2));
    const Vec3 target(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3));
    const Camera camera = make_camera(left_intrinsics(), look_at(center, target));
    const Vec3 X = target + Vec3(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3));
    Vec2 pixel;
    Mat23 J;
    if (camera.project(X, &pixel, &J) != Projection::kOk) continue;
    // Step 1e-6 m: truncation error ~ h^2 * third derivative ~ 1e-9 px, rounding ~ 1e-16 * 500 / h.
    const Real h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      Vec3 dX = Vec3::Zero();
      dX(c) = h;
      Vec2 plus, minus;
      CHECK(camera.project(X + dX, &plus) == Projection::kOk);
      CHECK(camera.project(X - dX, &minus) == Projection::kOk);
      const Vec2 numeric = (plus - minus) / (2 * h);
      // Entries are a few hundred px/m; agreement to 1e-6 relative is far below any modelling error.
      CHECK((numeric - J.col(c)).norm() <= 1e-6 * (1 + J.col(c).norm()));
    }
    ++checked;
  }
  CHECK(checked > 150);
}

TEST(Camera, PixelToRayInvertsProject) {
  std::mt19937 rng(5);
  const Camera camera = make_camera(left_intrinsics(), Mat4::Identity());
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vec2 pixel(uniform(rng, -0.5, 639.5), uniform(rng, -0.5, 479.5));
    Vec3 ray;
    CHECK(camera.pixel_to_ray(pixel, &ray));
    DOUBLES_EQUAL(1.0, ray.norm(), 1e-14);
    Vec2 back;
    CHECK(camera.project(ray * 1.7, &back) == Projection::kOk);
    CHECK((back - pixel).norm() < 1e-9);
    ++checked;
  }
  LONGS_EQUAL(500, checked);
}

TEST(Camera, RejectsBadCalibrations) {
  Message error;
  Camera camera;
  CameraIntrinsics in = pinhole();
  in.fx = -500;
  CHECK(camera.init(in, Mat4::Identity(), error) == Status::kInvalidArgument);
  STRCMP_CONTAINS("focal", error.c_str());
  CHECK_FALSE(camera.initialised());

  in = pinhole();
  in.k2 = std::nan("");
  CHECK(camera.init(in, Mat4::Identity(), error) == Status::kInvalidArgument);
  STRCMP_CONTAINS("non-finite", error.c_str());

  in = pinhole();
  in.width = capacity::kMaxImageWidth + 1;
  CHECK(camera.init(in, Mat4::Identity(), error) == Status::kInvalidArgument);
  STRCMP_CONTAINS("resolution", error.c_str());

  Mat4 scaled = Mat4::Identity();
  scaled(0, 0) = 1.001;
  CHECK(camera.init(pinhole(), scaled, error) == Status::kInvalidArgument);
  STRCMP_CONTAINS("not a rotation", error.c_str());

  Mat4 reflection = Mat4::Identity();
  reflection(2, 2) = -1;
  CHECK(camera.init(pinhole(), reflection, error) == Status::kInvalidArgument);
  STRCMP_CONTAINS("not a rotation", error.c_str());

  Mat4 last_row = Mat4::Identity();
  last_row(3, 0) = 0.5;
  CHECK(camera.init(pinhole(), last_row, error) == Status::kInvalidArgument);
  STRCMP_CONTAINS("last row", error.c_str());

  Mat4 infinite = Mat4::Identity();
  infinite(1, 3) = HUGE_VAL;
  CHECK(camera.init(pinhole(), infinite, error) == Status::kInvalidArgument);
  STRCMP_CONTAINS("non-finite", error.c_str());
}

TEST(Camera, ValidRadiusStopsAtTheFold) {
  const CameraIntrinsics in = strong_distortion();
  const Camera camera = make_camera(in, Mat4::Identity());
  const Real r = camera.valid_radius();
  // The slope 1 + 0.6 r^2 - 21 r^6 equals kMinRadialSlope at the valid radius.
  const Real slope = 1 + 0.6 * r * r - 21 * std::pow(r, 6);
  DOUBLES_EQUAL(camera_limits::kMinRadialSlope, slope, 1e-9);
  CHECK(r > 0.55 && r < 0.62);

  // A point at undistorted radius 0.8 (far outside the view): the raw polynomial folds it back to
  // r_d = 0.8 (1 + 0.128 - 3 * 0.262) = 0.27, i.e. 137 px from the centre, inside the image.
  const Real x = 0.8;
  const Real raw = x * (1 + 0.2 * x * x - 3 * std::pow(x, 6));
  CHECK(std::abs(500 * raw) < 200);
  Vec2 pixel(-1, -1);
  CHECK(camera.project(Vec3(x, 0, 1), &pixel) == Projection::kOutsideValidRadius);
  // Just inside the radius it still projects.
  CHECK(camera.project(Vec3(0.99 * r, 0, 1), &pixel) == Projection::kOk);
  // A pixel beyond the largest distorted radius has no ray.
  Vec3 ray;
  CHECK_FALSE(camera.pixel_to_ray(Vec2(319.5 + 500 * 0.7, 239.5), &ray));
  CHECK(camera.pixel_to_ray(Vec2(319.5 + 500 * 0.3, 239.5), &ray));
}

TEST(Camera, ValidRadiusWithoutFoldIsCappedBeyondTheCorners) {
  const Camera camera = make_camera(pinhole(), Mat4::Identity());
  // Pinhole: r_d = r, so the cap is 1.5 times the corner's normalised radius.
  const Real corner = std::hypot(320.0 / 500, 240.0 / 520);
  DOUBLES_EQUAL(camera_limits::kCornerRadiusFactor * corner, camera.valid_radius(), 1e-9);
}

TEST(Camera, DegenerateInputGivesStatusNotNaN) {
  const Camera camera = make_camera(left_intrinsics(), Mat4::Identity());
  Vec2 pixel(7, 7);
  Mat23 J = Mat23::Constant(3);
  CHECK(camera.project(Vec3(0.1, 0.1, 0), &pixel, &J) == Projection::kBehindCamera);
  CHECK(camera.project(Vec3(0.1, 0.1, -1), &pixel, &J) == Projection::kBehindCamera);
  CHECK(camera.project(Vec3(0, 0, camera_limits::kMinDepth), &pixel) == Projection::kBehindCamera);
  CHECK(camera.project(Vec3(1e300, 1e300, 1e-3), &pixel, &J) == Projection::kOutsideValidRadius);
  CHECK(camera.project(Vec3(1e300, -1e300, 1e300), &pixel, &J) == Projection::kOutsideValidRadius);
  // Untouched outputs on failure.
  DOUBLES_EQUAL(7, pixel(0), 0);
  DOUBLES_EQUAL(3, J(1, 2), 0);
  Vec3 ray;
  CHECK_FALSE(camera.pixel_to_ray(Vec2(std::nan(""), 3), &ray));
}

TEST(Camera, InImageUsesPixelCentres) {
  const Camera camera = make_camera(pinhole(), Mat4::Identity());
  CHECK(camera.in_image(Vec2(-0.5, -0.5)));
  CHECK(camera.in_image(Vec2(639.5, 479.5)));
  CHECK_FALSE(camera.in_image(Vec2(639.6, 100)));
  CHECK_FALSE(camera.in_image(Vec2(100, -0.6)));
  CHECK_FALSE(camera.in_image(Vec2(2, 100), 3));
  CHECK(camera.in_image(Vec2(2.5, 100), 3));
}

TEST(Camera, ProjectionDoesNotAllocate) {
  const Camera camera = make_camera(left_intrinsics(), look_at(Vec3(0, -1, 0.5), Vec3(0, 0, 0)));
  Real sum = 0;
  HeapCounter heap;
  for (int i = 0; i < 1000; ++i) {
    Vec2 pixel;
    Mat23 J;
    Vec3 ray;
    if (camera.project(Vec3(0.001 * i, 0.0, 0.1), &pixel, &J) == Projection::kOk) sum += pixel(0) + J(0, 0);
    if (camera.pixel_to_ray(Vec2(0.5 * i, 200), &ray)) sum += ray(0);
  }
  LONGS_EQUAL(0, heap.allocations());
  CHECK(sum != 0);
}
