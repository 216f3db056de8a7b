#include "v4l2/frame_pairing.hpp"

#include "moccd/hal/capture.hpp"

namespace moccd {
namespace hal {
namespace {

std::uint64_t distance(std::uint64_t a, std::uint64_t b) { return a > b ? a - b : b - a; }

bool earlier(const PairingHead& a, const PairingHead& b, PairingMode mode) {
  if (mode == PairingMode::kSequence && a.sequence != b.sequence) {
    // Wrap-safe: a precedes b when b is less than half the counter range ahead.
    return static_cast<std::int32_t>(a.sequence - b.sequence) < 0;
  }
  return a.timestamp_ns < b.timestamp_ns;
}

}  // namespace

PairingRules pairing_rules_with_defaults(PairingMode mode, std::uint64_t tolerance_ns,
                                         std::uint64_t partner_timeout_ns, int min_cameras,
                                         int camera_count, std::uint64_t frame_interval_ns) {
  PairingRules rules;
  rules.mode = mode;
  rules.tolerance_ns = pairing_tolerance_for(tolerance_ns, frame_interval_ns);
  rules.partner_timeout_ns = partner_timeout_ns != 0 ? partner_timeout_ns : 2 * frame_interval_ns;
  rules.min_cameras = min_cameras != 0 ? min_cameras : (camera_count > 1 ? 2 : 1);
  return rules;
}

PairingDecision decide_pairing(const PairingHead heads[], int camera_count,
                               const PairingRules& rules, std::uint64_t now_ns) {
  PairingDecision decision;
  int anchor = -1;
  for (int c = 0; c < camera_count; ++c) {
    if (!heads[c].has_frame) continue;
    if (anchor < 0 || earlier(heads[c], heads[anchor], rules.mode)) anchor = c;
  }
  if (anchor < 0) return decision;

  const PairingHead& a = heads[anchor];
  unsigned group = 0;
  int members = 0;
  bool all_expected_waiting = true;
  bool any_full = false;
  for (int c = 0; c < camera_count; ++c) {
    const PairingHead& h = heads[c];
    if (h.expected && !h.has_frame) all_expected_waiting = false;
    if (!h.has_frame) continue;
    any_full = any_full || h.queue_full;
    const bool same_instant = rules.mode == PairingMode::kSequence
                                  ? h.sequence == a.sequence &&
                                        distance(h.timestamp_ns, a.timestamp_ns) <= rules.tolerance_ns
                                  : h.timestamp_ns - a.timestamp_ns <= rules.tolerance_ns;
    if (same_instant) {
      group |= 1u << c;
      ++members;
    }
  }
  decision.anchor = anchor;
  decision.camera_mask = group;
  const std::uint64_t deadline = a.arrival_ns + rules.partner_timeout_ns;
  const bool closed = members == camera_count || all_expected_waiting || any_full ||
                      now_ns >= deadline;
  if (!closed) {
    decision.kind = PairingDecision::kWait;
    decision.wait_until_ns = deadline;
    return decision;
  }
  decision.kind = members >= rules.min_cameras ? PairingDecision::kDeliver
                                               : PairingDecision::kDiscard;
  return decision;
}

}  // namespace hal
}  // namespace moccd
