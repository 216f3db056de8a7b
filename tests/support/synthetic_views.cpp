#include "synthetic_views.hpp"

#include <algorithm>
#include <cmath>

namespace moccd {
namespace test {
namespace {

Mat4 pose_at(const Vec3& centre) {
  Mat4 T = Mat4::Identity();
  T.block<3, 1>(0, 3) = -centre;  // R = I: every camera looks along world +z
  return T;
}

// The x positions where the even-odd ray test of a point on row y flips: a point (x, y) is inside
// the polygon when an odd number of them lie beyond x. Sorted, so one row of subsamples needs one
// pass over the edges instead of one per subsample (the same comparisons, the same result).
void row_crossings(const std::vector<Vec2>& polygon, double y, std::vector<double>& crossings) {
  crossings.clear();
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    if ((a.y() > y) != (b.y() > y)) crossings.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
  }
  std::sort(crossings.begin(), crossings.end());
}

bool inside_row(const std::vector<double>& crossings, double x) {
  const std::size_t beyond =
      static_cast<std::size_t>(crossings.end() - std::upper_bound(crossings.begin(), crossings.end(), x));
  return (beyond & 1u) != 0;
}

}  // namespace

Rig make_test_rig(int cameras) {
  Rig rig;
  rig.camera_count = cameras;
  const Vec3 centres[3] = {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, -0.1, 0)};
  for (int c = 0; c < cameras; ++c) {
    CameraIntrinsics in;
    in.width = 640;
    in.height = 480;
    in.fx = 500;
    in.fy = 500;
    in.cx = 319.5;
    in.cy = 239.5;
    in.k1 = -0.05;
    in.k2 = 0.01;
    Message error;
    rig.cameras[c].init(in, pose_at(centres[c]), error);
    std::snprintf(rig.names[c], sizeof rig.names[c], "cam%d", c);
  }
  return rig;
}

PersonDimensions test_person() { return PersonDimensions{0.27, 0.19}; }

Phi test_phi() {
  Phi phi;
  phi << -0.20, 0.02, 1.20, 0.15, 0.10, 0.05, 0.25, 0.045, 0.040;
  return phi;
}

PhiCov test_prior_cov() {
  Phi sd;
  sd << 0.03, 0.03, 0.03, 0.1, 0.1, 0.1, 0.1, 0.005, 0.005;
  return sd.cwiseProduct(sd).asDiagonal();
}

void render_silhouettes(const Rig& rig, const PersonDimensions& person, const Phi& phi,
                        const ViewStyle& style, SyntheticViews& out) {
  LimbContour dense;
  Message error;
  dense.configure(person, capacity::kMaxSamplePoints, error);
  std::mt19937 rng(style.seed);
  std::normal_distribution<double> noise(0.0, style.noise_sigma);
  out.camera_count = rig.camera_count;
  static CameraContour contour;
  for (int c = 0; c < rig.camera_count; ++c) {
    const CameraIntrinsics& in = rig.cameras[c].intrinsics();
    std::vector<std::uint16_t>& px = out.pixels[c];
    px.assign(static_cast<std::size_t>(in.width) * in.height, 0);
    std::vector<Vec2> polygon;
    if (ok(dense.compute(phi, rig.cameras[c], contour))) {
      for (int k = 0; k < contour.sample_count; ++k) polygon.push_back(contour.samples[k].point);
    }
    double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
    for (const Vec2& p : polygon) {
      x0 = std::min(x0, p.x());
      x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y());
      y1 = std::max(y1, p.y());
    }
    std::vector<double> crossings[4];
    for (int y = 0; y < in.height; ++y) {
      const bool row_in_box = polygon.size() > 2 && y >= y0 - 1 && y <= y1 + 1;
      if (row_in_box) {
        for (int sy = 0; sy < 4; ++sy) row_crossings(polygon, y - 0.375 + 0.25 * sy, crossings[sy]);
      }
      for (int x = 0; x < in.width; ++x) {
        double coverage = 0;
        if (row_in_box && x >= x0 - 1 && x <= x1 + 1) {
          // 4x4 supersampling: antialiased edges as a real lens and sensor give.
          for (int sy = 0; sy < 4; ++sy) {
            for (int sx = 0; sx < 4; ++sx) {
              coverage += inside_row(crossings[sy], x - 0.375 + 0.25 * sx);
            }
          }
          coverage /= 16;
        }
        double background = style.background;
        if (style.texture_amplitude > 0) {
          background += style.texture_amplitude * std::sin(2 * M_PI * x / style.texture_period) *
                        std::cos(2 * M_PI * y / (1.7 * style.texture_period));
        }
        const double value = background + coverage * (style.limb - background) + noise(rng);
        px[static_cast<std::size_t>(y) * in.width + x] =
            static_cast<std::uint16_t>(std::clamp(std::lround(value), 0L, 255L));
      }
    }
    out.views[c] = ImageView{px.data(), in.width, in.height, in.width, 255};
  }
}

PointErrors point_errors(const Phi& a, const Phi& b, const PersonDimensions& person) {
  const LimbPoints pa = limb_points(a, person);
  const LimbPoints pb = limb_points(b, person);
  return PointErrors{(pa.p1 - pb.p1).norm(), (pa.p2 - pb.p2).norm(), (pa.p3 - pb.p3).norm()};
}

}  // namespace test
}  // namespace moccd
