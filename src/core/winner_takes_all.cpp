#include "moccd/winner_takes_all.hpp"

#include <algorithm>
#include <cmath>

namespace moccd {
namespace {

constexpr int kCriteria = 3;

// One criterion of a candidate, with its direction and tolerance.
struct Criterion {
  Real value(const WtaCandidate& c) const {
    switch (index) {
      case 0: return c.confirmation;
      case 1: return c.prediction_distance;
      default: return c.separation;
    }
  }
  int index;
  bool higher_is_better;
  WtaTolerance tolerance;
};

// a is better than b by more than the tolerance.
bool beats(Real a, Real b, const Criterion& criterion) {
  const Real margin = std::max(criterion.tolerance.absolute,
                               criterion.tolerance.relative * std::max(std::fabs(a), std::fabs(b)));
  const Real advantage = criterion.higher_is_better ? a - b : b - a;
  return advantage > margin;
}

}  // namespace

const char* wta_rule_name(WtaRule rule) {
  switch (rule) {
    case WtaRule::kTwoOfThree: return "two of three";
    case WtaRule::kFallbackRankSum: return "rank sum";
    case WtaRule::kSingleCandidate: return "single candidate";
    case WtaRule::kNoUsable: return "no usable candidate";
  }
  return "unknown";
}

bool wta_candidate_usable(const WtaCandidate& candidate) {
  return candidate.usable && std::isfinite(candidate.confirmation) &&
         std::isfinite(candidate.prediction_distance) && std::isfinite(candidate.separation);
}

WtaDecision winner_takes_all(const WtaCandidate* candidates, int count) {
  return winner_takes_all(candidates, count, WtaParameters{});
}

WtaDecision winner_takes_all(const WtaCandidate* candidates, int count,
                             const WtaParameters& parameters) {
  WtaDecision decision;
  if (candidates == nullptr || count <= 0 || count > capacity::kMaxFilters) return decision;

  int usable_count = 0;
  int last_usable = -1;
  for (int i = 0; i < count; ++i) {
    decision.usable[i] = wta_candidate_usable(candidates[i]);
    if (decision.usable[i]) {
      ++usable_count;
      last_usable = i;
    }
  }
  if (usable_count == 0) return decision;

  const Criterion criteria[kCriteria] = {{0, true, parameters.confirmation},
                                         {1, false, parameters.prediction_distance},
                                         {2, true, parameters.separation}};
  // ranks: how many usable candidates beat candidate i on criterion c.
  for (const Criterion& criterion : criteria) {
    for (int i = 0; i < count; ++i) {
      if (!decision.usable[i]) continue;
      int beaten_by = 0;
      bool beats_all = true;
      for (int j = 0; j < count; ++j) {
        if (j == i || !decision.usable[j]) continue;
        const Real vi = criterion.value(candidates[i]);
        const Real vj = criterion.value(candidates[j]);
        if (beats(vj, vi, criterion)) ++beaten_by;
        if (!beats(vi, vj, criterion)) beats_all = false;
      }
      decision.rank_sum[i] += beaten_by;
      if (beats_all) ++decision.criteria_won[i];
    }
  }

  if (usable_count == 1) {
    decision.winner = last_usable;
    decision.rule = WtaRule::kSingleCandidate;
    return decision;
  }
  for (int i = 0; i < count; ++i) {
    if (decision.usable[i] && decision.criteria_won[i] >= 2) {
      decision.winner = i;
      decision.rule = WtaRule::kTwoOfThree;
      return decision;
    }
  }
  // No majority: lowest rank sum, then lowest prediction distance, then lowest index.
  int best = -1;
  for (int i = 0; i < count; ++i) {
    if (!decision.usable[i]) continue;
    if (best < 0 || decision.rank_sum[i] < decision.rank_sum[best] ||
        (decision.rank_sum[i] == decision.rank_sum[best] &&
         candidates[i].prediction_distance < candidates[best].prediction_distance)) {
      best = i;
    }
  }
  decision.winner = best;
  decision.rule = WtaRule::kFallbackRankSum;
  return decision;
}

}  // namespace moccd
