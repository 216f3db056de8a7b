// Winner-Takes-All on constructed cases: every branch of the rule, ties, unusable candidates.
#include <limits>

#include "moccd/winner_takes_all.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;

namespace {

constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();
constexpr Real kInf = std::numeric_limits<Real>::infinity();

WtaCandidate candidate(Real confirmation, Real distance, Real separation) {
  return WtaCandidate{true, confirmation, distance, separation};
}

void check_rule(WtaRule expected, const WtaDecision& d) {
  STRCMP_EQUAL(wta_rule_name(expected), wta_rule_name(d.rule));
}

}  // namespace

TEST_GROUP(WinnerTakesAll){};

TEST(WinnerTakesAll, BestInTwoOfThreeWins) {
  // Candidate 1: best confirmation and closest to its prediction; candidate 2 separates best.
  const WtaCandidate c[] = {candidate(0.6, 2.0, 3.0), candidate(0.9, 1.0, 2.0), candidate(0.5, 3.0, 5.0)};
  const WtaDecision d = winner_takes_all(c, 3);
  LONGS_EQUAL(1, d.winner);
  check_rule(WtaRule::kTwoOfThree, d);
  LONGS_EQUAL(0, d.criteria_won[0]);
  LONGS_EQUAL(2, d.criteria_won[1]);
  LONGS_EQUAL(1, d.criteria_won[2]);
}

TEST(WinnerTakesAll, BestInAllThreeWins) {
  const WtaCandidate c[] = {candidate(0.6, 2.0, 3.0), candidate(0.5, 3.0, 2.0), candidate(0.9, 0.5, 5.0)};
  const WtaDecision d = winner_takes_all(c, 3);
  LONGS_EQUAL(2, d.winner);
  check_rule(WtaRule::kTwoOfThree, d);
  LONGS_EQUAL(3, d.criteria_won[2]);
  LONGS_EQUAL(0, d.rank_sum[2]);
}

TEST(WinnerTakesAll, TwoCandidatesTwoOfThree) {
  const WtaCandidate c[] = {candidate(0.9, 2.0, 3.0), candidate(0.5, 3.0, 5.0)};
  const WtaDecision d = winner_takes_all(c, 2);
  LONGS_EQUAL(0, d.winner);
  check_rule(WtaRule::kTwoOfThree, d);
}

// Each wins one criterion, so the rank sums decide: candidate 0 is first in confirmation and
// second in the other two (0 + 1 + 1 = 2); 1 is second, first, third (3); 2 is third, third,
// first (4).
TEST(WinnerTakesAll, ThreeWaySplitGoesToTheLowestRankSum) {
  const WtaCandidate c[] = {candidate(0.9, 2.0, 3.0), candidate(0.5, 1.0, 2.0), candidate(0.4, 3.0, 5.0)};
  const WtaDecision d = winner_takes_all(c, 3);
  check_rule(WtaRule::kFallbackRankSum, d);
  LONGS_EQUAL(1, d.criteria_won[0]);
  LONGS_EQUAL(1, d.criteria_won[1]);
  LONGS_EQUAL(1, d.criteria_won[2]);
  LONGS_EQUAL(2, d.rank_sum[0]);
  LONGS_EQUAL(3, d.rank_sum[1]);
  LONGS_EQUAL(4, d.rank_sum[2]);
  LONGS_EQUAL(0, d.winner);
}

// A cycle (each first once, second once, third once): equal rank sums, so the lowest prediction
// distance decides.
TEST(WinnerTakesAll, CyclicSplitGoesToTheClosestPrediction) {
  const WtaCandidate c[] = {candidate(0.9, 2.0, 1.0), candidate(0.5, 1.0, 2.0), candidate(0.7, 3.0, 5.0)};
  const WtaDecision d = winner_takes_all(c, 3);
  check_rule(WtaRule::kFallbackRankSum, d);
  LONGS_EQUAL(3, d.rank_sum[0]);
  LONGS_EQUAL(3, d.rank_sum[1]);
  LONGS_EQUAL(3, d.rank_sum[2]);
  LONGS_EQUAL(1, d.winner);
}

// Values within 1 % are ties: nobody wins confirmation or separation here, so the 2-of-3 rule
// does not apply even though candidate 1 is (barely) highest in both.
TEST(WinnerTakesAll, NearTiesAreTies) {
  const WtaCandidate c[] = {candidate(0.900, 2.0, 3.000), candidate(0.905, 2.5, 3.010)};
  const WtaDecision d = winner_takes_all(c, 2);
  check_rule(WtaRule::kFallbackRankSum, d);
  LONGS_EQUAL(1, d.criteria_won[0]);  // the distance: 2.0 against 2.5
  LONGS_EQUAL(0, d.criteria_won[1]);
  LONGS_EQUAL(0, d.winner);
  // Beyond the tolerance the same candidate wins two criteria.
  const WtaCandidate clear[] = {candidate(0.900, 2.0, 3.0), candidate(0.95, 2.5, 3.2)};
  const WtaDecision e = winner_takes_all(clear, 2);
  check_rule(WtaRule::kTwoOfThree, e);
  LONGS_EQUAL(1, e.winner);
}

// Two candidates share the best value: neither beats the other, so nobody wins that criterion.
TEST(WinnerTakesAll, ExactTieForTheBestWinsForNobody) {
  const WtaCandidate c[] = {candidate(0.9, 2.0, 3.0), candidate(0.9, 1.0, 3.0), candidate(0.5, 3.0, 1.0)};
  const WtaDecision d = winner_takes_all(c, 3);
  LONGS_EQUAL(0, d.criteria_won[0]);
  LONGS_EQUAL(1, d.criteria_won[1]);
  LONGS_EQUAL(0, d.criteria_won[2]);
  check_rule(WtaRule::kFallbackRankSum, d);
  LONGS_EQUAL(1, d.rank_sum[0]);  // beaten only on the distance
  LONGS_EQUAL(0, d.rank_sum[1]);
  LONGS_EQUAL(1, d.winner);
}

// Identical candidates: every rank sum and distance equal, the lowest index wins.
TEST(WinnerTakesAll, IdenticalCandidatesGoToTheLowestIndex) {
  const WtaCandidate c[] = {candidate(0.9, 1.0, 3.0), candidate(0.9, 1.0, 3.0), candidate(0.9, 1.0, 3.0)};
  const WtaDecision d = winner_takes_all(c, 3);
  check_rule(WtaRule::kFallbackRankSum, d);
  LONGS_EQUAL(0, d.winner);
}

// The tolerances are parameters: with none, the barely higher values win.
TEST(WinnerTakesAll, ToleranceIsAParameter) {
  const WtaCandidate c[] = {candidate(0.900, 2.0, 3.000), candidate(0.905, 2.5, 3.010)};
  WtaParameters exact;
  exact.confirmation = WtaTolerance{0, 0};
  exact.prediction_distance = WtaTolerance{0, 0};
  exact.separation = WtaTolerance{0, 0};
  const WtaDecision d = winner_takes_all(c, 2, exact);
  check_rule(WtaRule::kTwoOfThree, d);
  LONGS_EQUAL(1, d.winner);
}

// A failed fit never wins while a usable one exists, however good its figures look.
TEST(WinnerTakesAll, UnusableCandidatesNeverWin) {
  WtaCandidate c[] = {candidate(0.99, 0.1, 9.0), candidate(0.5, 3.0, 1.0), candidate(0.6, 2.0, 2.0)};
  c[0].usable = false;
  const WtaDecision d = winner_takes_all(c, 3);
  CHECK_FALSE(d.usable[0]);
  LONGS_EQUAL(0, d.criteria_won[0]);
  LONGS_EQUAL(2, d.winner);
  check_rule(WtaRule::kTwoOfThree, d);
}

TEST(WinnerTakesAll, OneUsableCandidateWinsAlone) {
  WtaCandidate c[] = {candidate(0.2, 9.0, 0.1), candidate(0.9, 1.0, 3.0), candidate(0.9, 1.0, 3.0)};
  c[1].usable = false;
  c[2].separation = kNaN;
  const WtaDecision d = winner_takes_all(c, 3);
  LONGS_EQUAL(0, d.winner);
  check_rule(WtaRule::kSingleCandidate, d);
  const WtaDecision single = winner_takes_all(c, 1);
  LONGS_EQUAL(0, single.winner);
  check_rule(WtaRule::kSingleCandidate, single);
}

TEST(WinnerTakesAll, NoUsableCandidateNoWinner) {
  WtaCandidate c[] = {candidate(0.9, 1.0, 3.0), candidate(0.9, 1.0, 3.0), candidate(0.9, 1.0, 3.0)};
  c[0].usable = false;
  c[1].confirmation = kNaN;
  c[2].prediction_distance = kInf;
  const WtaDecision d = winner_takes_all(c, 3);
  LONGS_EQUAL(-1, d.winner);
  check_rule(WtaRule::kNoUsable, d);
  LONGS_EQUAL(-1, winner_takes_all(c, 0).winner);
  LONGS_EQUAL(-1, winner_takes_all(nullptr, 3).winner);
  LONGS_EQUAL(-1, winner_takes_all(c, capacity::kMaxFilters + 1).winner);
}

// NaN in any criterion makes a candidate unusable, so it cannot block or take a criterion; the
// other two are compared as if it were absent.
TEST(WinnerTakesAll, NaNInACriterionMakesTheCandidateUnusable) {
  const WtaCandidate base[] = {candidate(0.6, 2.0, 3.0), candidate(0.9, 1.0, 2.0), candidate(0.5, 3.0, 5.0)};
  for (int criterion = 0; criterion < 3; ++criterion) {
    WtaCandidate c[3] = {base[0], base[1], base[2]};
    Real* fields[] = {&c[1].confirmation, &c[1].prediction_distance, &c[1].separation};
    *fields[criterion] = kNaN;
    const WtaDecision d = winner_takes_all(c, 3);
    CHECK_FALSE(d.usable[1]);
    CHECK(d.usable[0] && d.usable[2]);
    // Without candidate 1, candidate 0 has the higher confirmation and the lower distance.
    LONGS_EQUAL(0, d.winner);
    check_rule(WtaRule::kTwoOfThree, d);
  }
}
