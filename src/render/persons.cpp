#include "render/persons.hpp"

namespace moccd {
namespace render {
Person make_person(int index) {
  using P = Material::Pattern;
  Person p;
  switch (index % kPersonCount) {
    case 0:
      p.name = "p1";
      p.forearm_length = 0.245;
      p.hand_length = 0.172;
      p.girth = 0.90;
      p.upper_arm_length = 0.28;
      p.sleeve_end = 0.90;  // long striped sleeve, only the wrist bare
      p.skin = make_material(P::kSkin, 0.62, 0.10, 0.012);
      p.sleeve = make_material(P::kStripes, 0.38, 0.55, 0.016);
      p.shirt = make_material(P::kStripes, 0.38, 0.55, 0.016);
      break;
    case 1:
      p.name = "p2";
      p.forearm_length = 0.265;
      p.hand_length = 0.185;
      p.girth = 1.00;
      p.upper_arm_length = 0.30;
      p.sleeve_end = 0.42;  // checked shirt, sleeve rolled up to mid forearm
      p.skin = make_material(P::kSkin, 0.52, 0.12, 0.010);
      p.sleeve = make_material(P::kChecks, 0.45, 0.50, 0.028);
      p.shirt = make_material(P::kChecks, 0.45, 0.50, 0.028);
      break;
    case 2:
      p.name = "p3";
      p.forearm_length = 0.285;
      p.hand_length = 0.198;
      p.girth = 1.08;
      p.upper_arm_length = 0.31;
      p.sleeve_end = 0.0;  // dark T-shirt, bare forearm
      p.skin = make_material(P::kSkin, 0.56, 0.12, 0.011);
      p.sleeve = make_material(P::kKnit, 0.22, 0.25, 0.006);
      p.shirt = make_material(P::kKnit, 0.22, 0.25, 0.006);
      break;
    default:
      p.name = "p4";
      p.forearm_length = 0.300;
      p.hand_length = 0.210;
      p.girth = 1.15;
      p.upper_arm_length = 0.33;
      p.sleeve_end = 0.68;  // light knit sweater
      p.skin = make_material(P::kSkin, 0.42, 0.12, 0.012);
      p.sleeve = make_material(P::kKnit, 0.72, 0.18, 0.005);
      p.shirt = make_material(P::kKnit, 0.72, 0.18, 0.005);
      break;
  }
  return p;
}

}  // namespace render
}  // namespace moccd
