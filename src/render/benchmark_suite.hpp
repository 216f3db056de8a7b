// The standard benchmark suite: 14 sequences mirroring the paper's set (all five hand
// configurations, all four motions, four persons, mean distances 0.85 m to 1.75 m, at least 100
// image triples each), and a short suite of 3 of them with 30 frames for CI.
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

// The suite called `name` ("standard", "short", "validation" or "occlusion"); false for any
// other name.
bool suite_by_name(const std::string& name, std::vector<SequenceSpec>* suite);

}  // namespace render
}  // namespace moccd
