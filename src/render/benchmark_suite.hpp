// The standard benchmark suite: 14 sequences mirroring the paper's set (all five hand
// configurations, all four motions, four persons, mean distances 0.85 m to 1.75 m, at least 100
// image triples each), a short suite of 3 of them with 30 frames for CI, and the held-out
// suites below.
#pragma once

#include <string>
#include <vector>

#include "render/sequence_renderer.hpp"

namespace moccd {
namespace render {

std::vector<SequenceSpec> standard_suite();
std::vector<SequenceSpec> short_suite();
// The standard suite's 14 entries with other seeds (other scenes, textures and noise) and 80
// frames, named v01 to v14: held-out data, so that a change chosen on the standard suite can be
// checked on scenes it was not chosen on.
std::vector<SequenceSpec> validation_suite();

// Sequences for the safety figure beyond the benchmark: 4 entries of 120 frames (other seeds), two
// with a pole crossing in front of the limb (SequenceSpec::occluder), two in which the person
// moves out of the view and back (SequenceSpec::leave_view), named o01 to o04.
std::vector<SequenceSpec> occlusion_suite();

// The ranking suite, for telling accuracy changes apart: every configuration x motion x person
// (80 entries, motion slowest, person fastest) with 60 frames each, seeds 4001 to 4080 (disjoint
// from the other suites'), distances on 20 levels over the standard suite's 0.85-1.75 m, spread
// so that every person and every motion meets every level once. Named r01_screw_outstretched_p1
// to r80_pointing_pointing_p4.
std::vector<SequenceSpec> ranking_suite();

// The suite called `name` ("standard", "short", "validation", "occlusion" or "ranking"); false
// for any other name.
bool suite_by_name(const std::string& name, std::vector<SequenceSpec>* suite);

}  // namespace render
}  // namespace moccd
