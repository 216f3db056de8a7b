// Winner-Takes-All selection of the best MOCCD measurement of the bank (paper, section 4.2).
//
// Criteria: (i) the MOCCD's confirmation measurement, an indicator of convergence (higher is
// better); (ii) the distance of the measurement from its own filter's prediction
// (KinematicFilter::prediction_distance, lower is better); (iii) the separation of the grey-value
// statistics of the two sides along the model curve (higher is better). "A measurement that is
// better than any other in at least two criteria is deemed the winner."
//
// Exact rule, over the usable candidates only (usable set and all three criteria finite; a NaN or
// an infinity means the figure was not computed, so the candidate cannot be ranked):
// - "a beats b on a criterion" means a is better than b by more than the criterion's tolerance,
//   max(absolute, relative * max(|a|, |b|)). Values closer than that are a tie: nobody beats anybody.
// - A candidate wins a criterion when it beats every other usable candidate on it; so a criterion
//   has at most one winner, and none when the best two tie.
// - Two of three (kTwoOfThree): the candidate that wins at least two criteria. At most one can.
// - Otherwise (kFallbackRankSum), e.g. three candidates winning one criterion each, or ties: the
//   rank of a candidate on a criterion is the number of usable candidates that beat it (0 = best,
//   tied candidates share a rank); the lowest sum of ranks wins. This is the Borda count, the
//   usual extension of a majority vote to the case with no majority: it keeps the paper's three
//   criteria equal, and a candidate that is second everywhere beats one that is first once and
//   last twice. Equal sums go to the lowest prediction distance (the exact values): when the image
//   criteria cannot decide, the measurement that agrees best with the motion so far is the least
//   surprising choice, and if it is wrong its innovation is the smallest. Then the lowest index, so
//   the caller's order of the filters decides the last tie and the result is deterministic.
// - One usable candidate (kSingleCandidate): it wins; there is nothing to compare it with.
// - None usable (kNoUsable): winner -1; the tracker must not update its filters with anything.
#pragma once

#include "moccd/capacity.hpp"
#include "moccd/types.hpp"

namespace moccd {

struct WtaCandidate {
  bool usable;               // false: the fit failed (never wins while a usable one exists)
  Real confirmation;         // higher is better
  Real prediction_distance;  // lower is better
  Real separation;           // higher is better
};

enum class WtaRule { kTwoOfThree, kFallbackRankSum, kSingleCandidate, kNoUsable };

const char* wta_rule_name(WtaRule rule);

// Differences smaller than max(absolute, relative * max(|a|, |b|)) are ties.
struct WtaTolerance {
  Real relative;
  Real absolute;
};

struct WtaParameters {
  // Each criterion is a figure over a few hundred sample points of a fit that stops when its step
  // is small, not at the exact optimum: two instances that converged to the same optimum from
  // different starts differ only by that stopping tolerance, which 1 % covers, while a fit on
  // different image structure differs by far more. Treating such differences as ties hands the
  // decision to the other criteria instead of to rounding. The scale of the confirmation and of
  // the separation is the MOCCD's; a relative margin does not depend on it, so they get no
  // absolute one.
  WtaTolerance confirmation{0.01, 0.0};
  // Mahalanobis distances: below a hundredth of a standard deviation nobody is closer.
  WtaTolerance prediction_distance{0.01, 0.01};
  WtaTolerance separation{0.01, 0.0};
};

struct WtaDecision {
  int winner = -1;  // index into the candidates, -1 when none is usable
  WtaRule rule = WtaRule::kNoUsable;
  int criteria_won[capacity::kMaxFilters] = {};  // per candidate: criteria it beats all others on
  int rank_sum[capacity::kMaxFilters] = {};      // per usable candidate: sum of its three ranks
  bool usable[capacity::kMaxFilters] = {};       // per candidate: taken into account
};

// Candidates 0 .. count-1; count outside [0, kMaxFilters] or null candidates give kNoUsable.
WtaDecision winner_takes_all(const WtaCandidate* candidates, int count,
                             const WtaParameters& parameters);
WtaDecision winner_takes_all(const WtaCandidate* candidates, int count);

// usable and every criterion finite.
bool wta_candidate_usable(const WtaCandidate& candidate);

}  // namespace moccd
