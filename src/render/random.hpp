// Deterministic random numbers for the renderer. Every image is a pure function of the sequence
// seed and (frame, camera), so renders are byte-identical whatever the thread count or order.
//
// Take every draw in a statement of its own. C++ leaves the order of the calls inside one
// expression to the compiler (GCC evaluates function arguments right to left, clang left to right),
// so `Vec3(r.uniform(), r.uniform(), r.uniform())` renders another scene with each. The committed
// suites were rendered by GCC from such expressions; the statements that replaced them draw in
// GCC's order, which is why some draw z before y before x.
#pragma once

#include <cmath>
#include <cstdint>

#include "moccd/types.hpp"

namespace moccd {
namespace render {

// Mixes a few integers into one well-spread 64-bit key.
inline std::uint64_t hash_key(std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0,
                              std::uint64_t d = 0) {
  std::uint64_t h = a * 0x9E3779B97F4A7C15ULL;
  for (std::uint64_t v : {b, c, d}) {
    h ^= v + 0x632BE59BD9B4E019ULL + (h << 6) + (h >> 2);
    h *= 0xBF58476D1CE4E5B9ULL;
    h ^= h >> 31;
  }
  return h;
}

// splitmix64 stream: small state, good enough statistics for noise and scene layout.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller; one value per call keeps the stream simple).
  double normal() {
    double u = uniform();
    if (u < 1e-300) u = 1e-300;
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * uniform());
  }
  // -1 or +1.
  double sign() { return (next() & 1) ? 1.0 : -1.0; }

 private:
  std::uint64_t state_;
};

// Three standard normals, drawn z first (above).
inline Vec3 normal_vector_zyx(Random& r) {
  const double z = r.normal();
  const double y = r.normal();
  const double x = r.normal();
  return Vec3(x, y, z);
}

}  // namespace render
}  // namespace moccd
