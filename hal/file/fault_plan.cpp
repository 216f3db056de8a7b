#include "fault_plan.hpp"

namespace moccd {
namespace hal {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double FaultPlan::uniform(std::uint64_t salt, std::uint64_t frame, int camera) const {
  std::uint64_t state = seed ^ (salt * 0xD1B54A32D192ED03ULL);
  state ^= splitmix64(state) + frame * 0x9E3779B97F4A7C15ULL;
  state ^= splitmix64(state) + static_cast<std::uint64_t>(camera + 1) * 0xA24BAED4963EE407ULL;
  return static_cast<double>(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

bool FaultPlan::fires(int index, std::uint64_t frame, int camera) const {
  if (index < 0 || index >= count) return false;
  const FaultEvent& e = events[index];
  if (e.camera >= 0 && e.camera != camera) return false;
  if (frame < static_cast<std::uint64_t>(e.first_frame < 0 ? 0 : e.first_frame)) return false;
  if (e.last_frame >= 0 && frame > static_cast<std::uint64_t>(e.last_frame)) return false;
  if (e.probability >= 1.0) return true;
  if (e.probability <= 0.0) return false;
  return uniform(static_cast<std::uint64_t>(index) + 1, frame, camera) < e.probability;
}

}  // namespace hal
}  // namespace moccd
