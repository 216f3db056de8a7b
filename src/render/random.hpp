// Deterministic random numbers for the renderer. Every image is a pure function of the sequence
// seed and (frame, camera), so renders are byte-identical whatever the thread count or order.
#pragma once

#include <cmath>
#include <cstdint>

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

}  // namespace render
}  // namespace moccd
