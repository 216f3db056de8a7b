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

// The suite called `name` ("standard" or "short"); false for any other name.
bool suite_by_name(const std::string& name, std::vector<SequenceSpec>* suite);

}  // namespace render
}  // namespace moccd
