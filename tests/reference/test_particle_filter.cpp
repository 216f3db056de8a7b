// The particle filter reference method on the model's own silhouette: it follows a slow motion
// from a coarse start, is deterministic, uses the configured number of particles, and stays finite
// on images without any edge.
#include <algorithm>
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "moccd/contour.hpp"
#include "moccd/reference/curve_points.hpp"
#include "moccd/reference/particle_filter_method.hpp"
#include "reference_fixtures.hpp"
#include "test_length.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::test;

TEST_GROUP(ReferenceCurve) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

// The particle filter's plain curve is the MOCCD's contour: same points, same outward normals.
TEST(ReferenceCurve, MatchesTheContourOfTheModel) {
  const Rig rig = make_test_rig(3);
  LimbContour contour;
  Message message;
  CHECK_TRUE(ok(contour.configure(test_person(), 40, message)));
  static CameraContour expected;
  reference::CurvePoints curve;
  Phi phi = test_phi();
  for (int variant = 0; variant < 3; ++variant) {
    phi[kBeta2] += 0.2 * variant;
    for (int c = 0; c < 3; ++c) {
      CHECK_TRUE(ok(contour.compute(phi, rig.cameras[c], expected)));
      CHECK_TRUE(ok(reference::curve_points(phi, test_person(), rig.cameras[c], 40, curve)));
      LONGS_EQUAL(40, curve.count);
      for (int k = 0; k < 40; ++k) {
        DOUBLES_EQUAL(0, (curve.point[k] - expected.samples[k].point).norm(), 1e-9);
        DOUBLES_EQUAL(0, (curve.normal[k] - expected.samples[k].normal).norm(), 1e-9);
      }
    }
  }
}

TEST_GROUP(ParticleFilter) {
  void teardown() override { std::feclearexcept(FE_UNDERFLOW); }
};

// Measured with the defaults: mean error 1.9 cm over frames 10 to 19, worst point 4.5 cm (depth
// is the weak direction: one pixel of disparity over the 10 cm baseline is 2.4 cm at 1.2 m).
TEST(ParticleFilter, TracksASlowMotionFromACoarseStart) {
  // The slow builds run two frames: enough for finite output and a valid pose, not for accuracy.
  const int frames = test_count(20, 2);
  const SilhouetteSequence seq = slow_sequence(frames);
  ParticleFilterParams params;
  if (kShortTests) params.particles = 500;
  ParticleFilterMethod pf{params};
  const std::vector<TrackOutput> outputs = run_method(pf, seq, frames);
  const PointErrors start = point_errors(coarse_start(seq.truth[0]), seq.truth[0], seq.person);
  double worst_late = 0, mean_late = 0;
  for (int f = 0; f < frames; ++f) {
    const TrackOutput& out = outputs[static_cast<std::size_t>(f)];
    CHECK_TRUE(out.pose_valid);
    CHECK_TRUE(out.state == TrackState::kTracking);
    CHECK_TRUE(output_finite(out));
    const PointErrors e = point_errors(out.phi, seq.truth[static_cast<std::size_t>(f)], seq.person);
    DOUBLES_EQUAL(0, (out.points.p2 - limb_points(out.phi, seq.person).p2).norm(), 1e-12);
    if (f >= 10) {
      worst_late = std::max(worst_late, e.max());
      mean_late += (e.p1 + e.p2 + e.p3) / 3 / 10;
    }
  }
  if (kShortTests) return;
  std::printf("pf: start error %.3f m, frames 10-19 mean %.3f m, worst %.3f m\n", start.max(), mean_late, worst_late);
  CHECK_TRUE(mean_late < 0.03);
  CHECK_TRUE(worst_late < 0.07);
}

TEST(ParticleFilter, UsesTheConfiguredNumberOfParticles) {
  const SilhouetteSequence seq = slow_sequence(2);
  ParticleFilterParams params;
  params.particles = 777;
  ParticleFilterMethod pf{params};
  run_method(pf, seq, 2);
  LONGS_EQUAL(777, pf.particle_count());
  LONGS_EQUAL(777, static_cast<long>(pf.weights().size()));
  LONGS_EQUAL(777L * 3, static_cast<long>(pf.last_evaluations()));  // every particle in every camera
  double total = 0;
  for (double w : pf.weights()) total += w;
  DOUBLES_EQUAL(1.0, total, 1e-9);

  ParticleFilterMethod defaults{ParticleFilterParams{}};
  run_method(defaults, seq, 1);
  LONGS_EQUAL(10000, defaults.particle_count());  // the paper's figure
  LONGS_EQUAL(30000L, static_cast<long>(defaults.last_evaluations()));
}

// Same seed, same result, whatever the number of threads; another seed gives another cloud.
TEST(ParticleFilter, IsDeterministicWithAFixedSeed) {
  const SilhouetteSequence seq = slow_sequence(3);
  ParticleFilterParams params;
  params.particles = 500;
  params.threads = 1;
  ParticleFilterMethod one{params};
  params.threads = 2;
  ParticleFilterMethod two{params};
  params.seed = 99;
  ParticleFilterMethod other{params};
  const std::vector<TrackOutput> a = run_method(one, seq, 3);
  const std::vector<TrackOutput> b = run_method(two, seq, 3);
  const std::vector<TrackOutput> c = run_method(other, seq, 3);
  for (int f = 0; f < 3; ++f) {
    for (int i = 0; i < kPhiDim; ++i) {
      CHECK_TRUE(a[static_cast<std::size_t>(f)].phi[i] == b[static_cast<std::size_t>(f)].phi[i]);
    }
  }
  CHECK_TRUE((a[2].phi - c[2].phi).norm() > 0);
}

// Flat images and cameras that deliver nothing: no edge anywhere, every particle equally likely;
// the estimate stays finite and near the cloud it came from.
TEST(ParticleFilter, StaysFiniteOnFlatAndBlankImages) {
  const Rig rig = make_test_rig(3);
  FlatViews flat(rig, 128);
  FlatViews black(rig, 0);
  const ImageView blank[capacity::kMaxCameras] = {};
  ParticleFilterParams params;
  params.particles = 500;
  ParticleFilterMethod pf{params};
  std::string error;
  CHECK_TRUE(ok(pf.init(rig, test_person(), test_phi(), 0x7, error)));
  const ImageView* frames[] = {flat.views, black.views, blank, flat.views, blank};
  for (int f = 0; f < 5; ++f) {
    TrackOutput out;
    CHECK_TRUE(ok(pf.step(static_cast<std::uint64_t>(f), frame_stamp(f), frames[f], out)));
    CHECK_TRUE(output_finite(out));
    CHECK_TRUE(out.pose_valid);
    DOUBLES_EQUAL(0, out.separation, 0);  // no sample point found an edge
    CHECK_TRUE(point_errors(out.phi, test_phi(), test_person()).max() < 0.3);
  }
}

TEST(ParticleFilter, RefusesBadParametersAndRigs) {
  ParticleFilterParams params;
  params.particles = 0;
  ParticleFilterMethod none{params};
  ParticleFilterMethod pf{ParticleFilterParams{}};
  check_refuses_bad_input(none, pf);
  STRCMP_EQUAL("pf", make_particle_filter_method(ParticleFilterParams{})->name());
}
