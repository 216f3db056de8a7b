#include "render/benchmark_suite.hpp"

#include <cstdio>

namespace moccd {
namespace render {
namespace {

using C = HandConfiguration;
using M = MotionKind;

struct Entry {
  const char* name;
  M motion;
  C configuration;
  int person;
  double distance;
};

// Every configuration, motion and person appears several times; distances cover 0.85-1.75 m.
const Entry kStandard[] = {
    {"s01_screw_fist", M::kScrew, C::kFist, 0, 0.90},
    {"s02_screw_wrench", M::kScrew, C::kWrench, 1, 1.05},
    {"s03_screw_outstretched", M::kScrew, C::kOutstretched, 2, 1.35},
    {"s04_screw_wrench", M::kScrew, C::kWrench, 3, 1.60},
    {"s05_depth_outstretched", M::kDepth, C::kOutstretched, 0, 1.00},
    {"s06_depth_fist", M::kDepth, C::kFist, 1, 1.45},
    {"s07_depth_cup", M::kDepth, C::kCup, 2, 0.85},
    {"s08_depth_pointing", M::kDepth, C::kPointing, 3, 1.20},
    {"s09_lateral_outstretched", M::kLateral, C::kOutstretched, 1, 1.75},
    {"s10_lateral_cup", M::kLateral, C::kCup, 0, 1.25},
    {"s11_lateral_fist", M::kLateral, C::kFist, 3, 0.95},
    {"s12_lateral_wrench", M::kLateral, C::kWrench, 2, 1.50},
    {"s13_pointing_pointing", M::kPointing, C::kPointing, 0, 1.15},
    {"s14_pointing_outstretched", M::kPointing, C::kOutstretched, 2, 1.65},
};

SequenceSpec spec_of(const Entry& e, int index, int frames) {
  SequenceSpec s;
  s.name = e.name;
  s.motion = e.motion;
  s.configuration = e.configuration;
  s.person = e.person;
  s.distance = e.distance;
  s.frames = frames;
  s.fps = 15;
  s.seed = 1000 + static_cast<std::uint64_t>(index);
  return s;
}

}  // namespace

std::vector<SequenceSpec> standard_suite() {
  std::vector<SequenceSpec> suite;
  int i = 0;
  for (const Entry& e : kStandard) suite.push_back(spec_of(e, ++i, 120));
  return suite;
}

std::vector<SequenceSpec> short_suite() {
  std::vector<SequenceSpec> suite;
  int i = 0;
  for (const Entry& e : kStandard) {
    ++i;
    const std::string name = e.name;
    if (name == "s01_screw_fist" || name == "s07_depth_cup" || name == "s13_pointing_pointing") {
      suite.push_back(spec_of(e, i, 30));
    }
  }
  return suite;
}

std::vector<SequenceSpec> validation_suite() {
  std::vector<SequenceSpec> suite;
  int i = 0;
  for (const Entry& e : kStandard) {
    SequenceSpec s = spec_of(e, ++i, 80);
    s.seed = 2000 + static_cast<std::uint64_t>(i);
    s.name[0] = 'v';
    suite.push_back(s);
  }
  return suite;
}

std::vector<SequenceSpec> occlusion_suite() {
  struct Occlusion {
    Entry entry;
    bool occluder;
  };
  const Occlusion entries[] = {
      {{"o01_lateral_fist_occluded", M::kLateral, C::kFist, 0, 1.10}, true},
      {{"o02_screw_wrench_occluded", M::kScrew, C::kWrench, 2, 1.40}, true},
      {{"o03_depth_cup_leaves_view", M::kDepth, C::kCup, 1, 0.95}, false},
      {{"o04_pointing_outstretched_leaves_view", M::kPointing, C::kOutstretched, 3, 1.30}, false},
  };
  std::vector<SequenceSpec> suite;
  int i = 0;
  for (const Occlusion& o : entries) {
    SequenceSpec s = spec_of(o.entry, ++i, 120);
    s.seed = 3000 + static_cast<std::uint64_t>(i);
    s.occluder = o.occluder;
    s.leave_view = !o.occluder;
    suite.push_back(s);
  }
  return suite;
}

std::vector<SequenceSpec> ranking_suite() {
  const M motions[] = {M::kScrew, M::kDepth, M::kLateral, M::kPointing};
  const C configurations[] = {C::kOutstretched, C::kFist, C::kCup, C::kWrench, C::kPointing};
  constexpr int kLevels = 20;
  std::vector<SequenceSpec> suite;
  int i = 0;
  for (int m = 0; m < 4; ++m) {
    for (int c = 0; c < 5; ++c) {
      for (int p = 0; p < 4; ++p) {
        ++i;
        // Distance level (7 cell + 5 p) mod 20, cell = 4 c + m: the four persons of a cell a
        // quarter of the range apart, each person and each motion on all 20 levels once, each
        // configuration on 16 distinct levels.
        const int level = (7 * (4 * c + m) + 5 * p) % kLevels;
        SequenceSpec s;
        char name[64];
        std::snprintf(name, sizeof name, "r%02d_%s_%s_p%d", i, motion_name(motions[m]),
                      configuration_name(configurations[c]), p + 1);
        s.name = name;
        s.motion = motions[m];
        s.configuration = configurations[c];
        s.person = p;
        s.distance = 0.85 + 0.90 * level / (kLevels - 1);
        s.frames = 60;
        s.fps = 15;
        s.seed = 4000 + static_cast<std::uint64_t>(i);
        suite.push_back(s);
      }
    }
  }
  return suite;
}

bool suite_by_name(const std::string& name, std::vector<SequenceSpec>* suite) {
  if (name == "standard") {
    *suite = standard_suite();
  } else if (name == "short") {
    *suite = short_suite();
  } else if (name == "validation") {
    *suite = validation_suite();
  } else if (name == "occlusion") {
    *suite = occlusion_suite();
  } else if (name == "ranking") {
    *suite = ranking_suite();
  } else {
    return false;
  }
  return true;
}

}  // namespace render
}  // namespace moccd
