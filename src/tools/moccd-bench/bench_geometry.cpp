// Benchmarks of the geometry chain: LimbContour::compute (13 outline points, projection with
// distortion, Akima curve, K samples with normals and 2x9 Jacobians) for a three-camera rig, and
// its parts. The rig and poses resemble the sensor head: three cameras about 1.5 m from the limb,
// with the distortion of a real calibration (OpenCV's left_intrinsics.yml). These use their own
// scene (64 random poses, fixed seed), not the rendered sequence, so every contour is complete.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>

#include "moccd/camera.hpp"
#include "moccd/contour.hpp"
#include "moccd/limb_model.hpp"

namespace {

using namespace moccd;

CameraIntrinsics left_intrinsics() {
  CameraIntrinsics in;
  in.width = 640;
  in.height = 480;
  in.fx = in.fy = 5.3591573396163199e+02;
  in.cx = 3.4228315473308373e+02;
  in.cy = 2.3557082909788173e+02;
  in.k1 = -2.6637260909660682e-01;
  in.k2 = -3.8588898922304653e-02;
  in.p1 = 1.7831947042852964e-03;
  in.p2 = -2.8122100441115472e-04;
  in.k3 = 2.3839153080878486e-01;
  return in;
}

Mat4 look_at(const Vec3& center, const Vec3& target) {
  const Vec3 z = (target - center).normalized();
  const Vec3 x = z.cross(Vec3(0, 0, 1)).normalized();
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = R;
  T.topRightCorner<3, 1>() = -R * center;
  return T;
}

struct Scene {
  Camera cameras[3];
  Phi poses[64];
  Scene() {
    const Vec3 target(0.2, 0, 0);
    const Vec3 centers[3] = {Vec3(0.2, -1.4, 0.6), Vec3(-0.9, -1.0, 0.7), Vec3(1.3, -1.0, 0.5)};
    Message error;
    for (int c = 0; c < 3; ++c) cameras[c].init(left_intrinsics(), look_at(centers[c], target), error);
    std::mt19937 rng(7);
    std::uniform_real_distribution<Real> u(-1, 1);
    for (Phi& phi : poses) {
      phi << 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng), 0.5 * u(rng), 0.6 * u(rng), 0.7 * u(rng), 0.9 * u(rng),
          0.045 + 0.01 * u(rng), 0.042 + 0.007 * u(rng);
    }
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

const PersonDimensions kPerson{0.27, 0.19};

// One optimiser iteration's geometry: the contour of all three cameras, K samples each.
void BM_ContourThreeCameras(benchmark::State& state) {
  const Scene& s = scene();
  LimbContour contour;
  Message error;
  contour.configure(kPerson, static_cast<int>(state.range(0)), error);
  static CameraContour out[3];
  int i = 0;
  long computed = 0, complete = 0;
  for (auto _ : state) {
    const Phi& phi = s.poses[i++ % 64];
    for (int c = 0; c < 3; ++c) {
      complete += contour.compute(phi, s.cameras[c], out[c]) == Status::kOk ? 1 : 0;
      ++computed;
    }
    benchmark::ClobberMemory();
  }
  state.counters["samples"] = static_cast<double>(3 * state.range(0));
  // Share of contours that ran to the end (kOk): early exits would flatter the timing.
  state.counters["ok_share"] = static_cast<double>(complete) / static_cast<double>(computed);
}
BENCHMARK(BM_ContourThreeCameras)->Arg(32)->Arg(64)->Arg(capacity::kMaxSamplePoints);

void BM_ProjectWithJacobian(benchmark::State& state) {
  const Scene& s = scene();
  Vec3 X(0.2, 0.01, 0.02);
  Vec2 pixel;
  Mat23 J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.cameras[0].project(X, &pixel, &J));
    benchmark::DoNotOptimize(J);
    X(0) += 1e-9;
  }
}
BENCHMARK(BM_ProjectWithJacobian);

void BM_LimbPointsWithJacobians(benchmark::State& state) {
  const Scene& s = scene();
  Mat3x9 J2, J3;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(limb_points(s.poses[i++ % 64], kPerson, &J2, &J3));
    benchmark::DoNotOptimize(J3);
  }
}
BENCHMARK(BM_LimbPointsWithJacobians);

}  // namespace
