// The four angles of phi live on a circle: differences and updates wrap to (-pi, pi].
#pragma once

#include <cmath>

#include "moccd/types.hpp"

namespace moccd {

inline constexpr Real kPi = 3.14159265358979323846;

inline Real wrap_angle(Real angle) {
  Real wrapped = std::remainder(angle, 2 * kPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2 * kPi;
  return wrapped;
}

inline bool is_angle_index(int i) { return i >= kAlpha1 && i <= kBeta2; }

// a - b with the angle components wrapped.
inline Phi phi_difference(const Phi& a, const Phi& b) {
  Phi d = a - b;
  for (int i = kAlpha1; i <= kBeta2; ++i) d[i] = wrap_angle(d[i]);
  return d;
}

inline void wrap_phi_angles(Phi& phi) {
  for (int i = kAlpha1; i <= kBeta2; ++i) phi[i] = wrap_angle(phi[i]);
}

}  // namespace moccd
