// The four test persons of the standard suite: different forearm and hand lengths, girths, skin
// and clothes (a striped long sleeve, a rolled-up checked sleeve, short sleeves, a light knit).
#pragma once

#include "render/actor.hpp"

namespace moccd {
namespace render {

inline constexpr int kPersonCount = 4;

// Person 0..3.
Person make_person(int index);

}  // namespace render
}  // namespace moccd
