// moccd-converge: the convergence radius of one MOCCD fit on recorded sequences (issue: MOCCD,
// "from starts perturbed by several cm and degrees the fit returns to within millimetres").
//
// For sampled frames of each sequence the true phi is rebuilt from the ground truth (p1 and the
// two axes; the radii are the sequence's coarse `init` radii, all a user would know), moved by a
// random offset of the given size, and fitted once from there with the tracker's initial prior.
// Per offset size it prints the error of p1, p2, p3 after the fit and the confirmation
// measurement of fits that returned (every point within --converged-cm) and of those that did not,
// so the table also shows whether the confirmation separates them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "file/pgm_reader.hpp"
#include "moccd/angles.hpp"
#include "moccd/eval/tool_input.hpp"
#include "moccd/eval/tracker_settings.hpp"
#include "moccd/io/sequence.hpp"
#include "moccd/moccd.hpp"
#include "moccd/tracker.hpp"
#include "render/sequence_renderer.hpp"

using namespace moccd;

namespace {

struct Options {
  std::vector<double> offsets_cm = {0, 1, 2, 3, 5, 8};
  double degrees_per_cm = 2.0;  // angle offset that goes with each cm of position offset
  int trials = 4;               // random offsets per frame and size
  int every = 10;               // every Nth frame with ground truth
  double converged_cm = 2.0;
  unsigned seed = 1;
  std::vector<int> cameras;  // empty: all
  eval::TrackerSettings settings;  // the tracker's, so that a setting's fit can be measured
  std::vector<std::string> dirs;
};

const char* kUsage =
    "usage: moccd-converge [options] SEQUENCE_DIR...\n"
    "Fits the MOCCD once from the ground truth moved by random offsets and reports, per offset\n"
    "size, the error after the fit and the confirmation of fits that returned and that did not.\n"
    "\n"
    "options:\n"
    "  --offsets-cm LIST      comma-separated offsets of p1 in cm (default 0,1,2,3,5,8)\n"
    "  --degrees-per-cm X     offset of each angle per cm of p1 offset (default 2)\n"
    "  --trials N             random offsets per frame and size (default 4)\n"
    "  --every N              every Nth frame (default 10)\n"
    "  --converged-cm X       a fit has returned when p1, p2 and p3 are all within X cm (default 2)\n"
    "  --seed N               random seed (default 1)\n"
    "  --cameras LIST         comma-separated camera indices to fit with (default all)\n"
    "  --set KEY=VALUE        one tracker setting by its dotted key, as moccd-eval takes it, e.g.\n"
    "                         --set tracker.moccd.hand_outline=pointing; repeatable. The fit uses\n"
    "                         tracker.moccd and tracker.initial_sigma (its prior)\n"
    "  --help                 this text\n";

// false with the reason in `error` when a --set is refused; false with it empty on any other
// bad command line.
bool parse(int argc, char** argv, Options& o, std::string& error) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--offsets-cm" && has_value) {
      o.offsets_cm.clear();
      for (const std::string& item : eval::split_commas(argv[++i])) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !(v >= 0)) return false;
        o.offsets_cm.push_back(v);
      }
    } else if (a == "--degrees-per-cm" && has_value) {
      o.degrees_per_cm = std::atof(argv[++i]);
    } else if (a == "--trials" && has_value) {
      o.trials = std::atoi(argv[++i]);
    } else if (a == "--every" && has_value) {
      o.every = std::atoi(argv[++i]);
    } else if (a == "--converged-cm" && has_value) {
      o.converged_cm = std::atof(argv[++i]);
    } else if (a == "--cameras" && has_value) {
      for (const std::string& item : eval::split_commas(argv[++i])) {
        if (item.size() != 1 || item[0] < '0' || item[0] >= '0' + capacity::kMaxCameras) return false;
        o.cameras.push_back(item[0] - '0');
      }
    } else if (a == "--seed" && has_value) {
      o.seed = static_cast<unsigned>(std::atoi(argv[++i]));
    } else if (a == "--set" && has_value) {
      if (!o.settings.assign(argv[++i], error)) return false;
    } else if (a.size() > 1 && a[0] == '-') {
      return false;
    } else {
      o.dirs.push_back(a);
    }
  }
  if (!o.settings.check(error)) return false;
  return !o.dirs.empty() && o.trials > 0 && o.every > 0 && o.converged_cm > 0 &&
         o.degrees_per_cm >= 0;
}

struct Outcome {
  double error_cm[3];
  double along_cm;  // |component of the wrist's error along the forearm|: the aperture direction
  double confirmation;
  bool usable;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  std::string parse_error;
  if (!parse(argc, argv, options, parse_error)) {
    if (!parse_error.empty()) {
      std::fprintf(stderr, "moccd-converge: %s\n", parse_error.c_str());
    } else {
      std::fprintf(stderr, "moccd-converge: bad command line (an unknown option, a bad value or no "
                   "SEQUENCE_DIR)\n%s", kUsage);
    }
    return 2;
  }
  // The prior and parameters the tracker starts a track with.
  const TrackerConfig& tracker = options.settings.config();
  const PhiCov prior_cov = tracker.initial_sigma.cwiseProduct(tracker.initial_sigma).asDiagonal();
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> gauss(0, 1);
  std::vector<std::vector<Outcome>> outcomes(options.offsets_cm.size());
  auto moccd = std::make_unique<Moccd>();

  for (const std::string& dir : options.dirs) {
    SequenceInfo info;
    Rig rig;
    std::string error;
    std::vector<GroundTruthRow> rows;
    if (!eval::load_sequence_with_truth(dir, info, rig, rows, error)) {
      std::fprintf(stderr, "moccd-converge: %s\n", error.c_str());
      return 1;
    }
    Message message;
    if (!ok(moccd->configure(tracker.moccd, info.person, message))) {
      std::fprintf(stderr, "moccd-converge: %s\n", message.c_str());
      return 1;
    }
    std::vector<std::vector<std::uint16_t>> storage(rig.camera_count);
    ImageBuffer buffers[capacity::kMaxCameras];
    for (const GroundTruthRow& row : rows) {
      if (row.frame % options.every != 0 || row.frame >= info.frames) continue;
      ImageView images[capacity::kMaxCameras];
      for (int c = 0; c < rig.camera_count; ++c) {
        const CameraIntrinsics& in = rig.cameras[c].intrinsics();
        storage[c].resize(static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height));
        buffers[c] = ImageBuffer{storage[c].data(), in.width, in.height, in.width, 255};
        char path[4096];
        frame_image_path(dir.c_str(), c, row.frame, path, sizeof path);
        if (!ok(hal::read_pgm(path, buffers[c], message))) {
          std::fprintf(stderr, "moccd-converge: %s\n", message.c_str());
          return 1;
        }
        images[c] = buffers[c].view();
      }
      for (int c = 0; c < rig.camera_count && !options.cameras.empty(); ++c) {
        if (std::find(options.cameras.begin(), options.cameras.end(), c) == options.cameras.end()) {
          images[c] = ImageView{};
        }
      }
      const Phi truth = render::phi_of(row.points, info.init[kR1], info.init[kR4]);
      for (std::size_t level = 0; level < options.offsets_cm.size(); ++level) {
        const double offset_m = options.offsets_cm[level] * 0.01;
        const double offset_rad = options.offsets_cm[level] * options.degrees_per_cm * kPi / 180;
        for (int t = 0; t < (offset_m > 0 ? options.trials : 1); ++t) {
          Vec3 direction(gauss(rng), gauss(rng), gauss(rng));
          Phi start = truth;
          start.head<3>() += offset_m * direction.normalized();
          for (int a = kAlpha1; a <= kBeta2; ++a) start[a] += (rng() & 1 ? 1 : -1) * offset_rad;
          const MoccdResult& r = moccd->fit(rig, images, start, prior_cov);
          const LimbPoints fitted = limb_points(r.mean, info.person);
          Outcome o;
          o.error_cm[0] = 100 * (fitted.p1 - row.points.p1).norm();
          o.error_cm[1] = 100 * (fitted.p2 - row.points.p2).norm();
          o.error_cm[2] = 100 * (fitted.p3 - row.points.p3).norm();
          const Vec3 axis = (row.points.p2 - row.points.p1).normalized();
          o.along_cm = 100 * std::abs(axis.dot(fitted.p2 - row.points.p2));
          o.confirmation = r.confirmation;
          o.usable = r.usable();
          outcomes[level].push_back(o);
        }
      }
    }
    std::fprintf(stderr, "moccd-converge: %s done (%zu of %zu)\n", info.name.c_str(),
                 static_cast<std::size_t>(&dir - &options.dirs[0]) + 1, options.dirs.size());
  }

  std::printf("offset    fits  median error after the fit [cm]   p2 along  returned  confirmation\n");
  std::printf("[cm/deg]         p1      p2      p3   forearm [cm]   (<%.0f cm)  returned  not\n",
              options.converged_cm);
  for (std::size_t level = 0; level < options.offsets_cm.size(); ++level) {
    std::vector<double> e[3], along, conf_in, conf_out;
    for (const Outcome& o : outcomes[level]) {
      for (int p = 0; p < 3; ++p) e[p].push_back(o.error_cm[p]);
      along.push_back(o.along_cm);
      const bool returned = o.usable && std::max({o.error_cm[0], o.error_cm[1], o.error_cm[2]}) <
                                            options.converged_cm;
      (returned ? conf_in : conf_out).push_back(o.confirmation);
    }
    const std::size_t n = outcomes[level].size();
    std::printf("%4.1f/%-4.1f %5zu  %6.2f  %6.2f  %6.2f   %8.2f   %7.0f %%   %6.2f  %6.2f\n",
                options.offsets_cm[level], options.offsets_cm[level] * options.degrees_per_cm, n,
                median(e[0]), median(e[1]), median(e[2]), median(along),
                n ? 100.0 * conf_in.size() / n : 0.0, mean(conf_in), mean(conf_out));
  }
  return 0;
}
