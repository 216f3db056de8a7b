// Shared pieces of the filter tests: a deterministic Gaussian source and a typical starting pose.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "moccd/kinematic_filter.hpp"

namespace moccd {
namespace test {

// Standard normal numbers from a fixed seed. Box-Muller on the raw bits of mt19937_64 (whose
// sequence the standard fixes), so the numbers do not depend on the library's distributions.
class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : engine_(seed) {}
  Real operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const Real u1 = uniform_open();
    const Real u2 = uniform_open();
    const Real radius = std::sqrt(-2 * std::log(u1));
    const Real angle = 2 * 3.14159265358979323846 * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }
  // A uniform number in (0, 1).
  Real uniform_open() { return (static_cast<Real>(engine_() >> 11) + 0.5) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  Real spare_ = 0;
};

// A forearm held in front of the cameras: elbow 1.5 m away, radii of an adult arm.
inline Phi typical_phi() {
  Phi phi;
  phi << 0.1, 0.2, 1.5, 0.1, 0.2, 0.3, 0.4, 0.045, 0.03;
  return phi;
}

inline PhiCov diagonal_cov(const PhiGroups& sigma) {
  return per_parameter(sigma).array().square().matrix().asDiagonal();
}

inline MotionModel model_at(int i) { return static_cast<MotionModel>(i); }

}  // namespace test
}  // namespace moccd
