// Scoring as dataset-format.md defines it, on hand-computed cases.
#include <Eigen/Core>

#include "moccd/eval/scoring.hpp"

#include <CppUTest/TestHarness.h>

using namespace moccd;
using namespace moccd::eval;

namespace {

LimbPoints points(double x1, double x2, double x3) {
  return LimbPoints{Vec3(x1, 0, 0), Vec3(x2, 0, 0), Vec3(x3, 0, 0)};
}

SequenceScore scored(const char* name, double e1, double e2, double e3) {
  SequenceScorer scorer(name);
  const LimbPoints truth = points(0, 0, 0);
  scorer.add_frame(points(e1, e2, e3), true, &truth);
  return scorer.result();
}

}  // namespace

TEST_GROUP(EvalBuckets){};

TEST(EvalBuckets, EdgesBelongToTheUpperBucket) {
  CHECK(bucket_of(0.0) == Bucket::kVeryGood);
  CHECK(bucket_of(0.0299999) == Bucket::kVeryGood);
  CHECK(bucket_of(0.03) == Bucket::kGood);
  CHECK(bucket_of(0.0599999) == Bucket::kGood);
  CHECK(bucket_of(0.06) == Bucket::kSatisfactory);
  CHECK(bucket_of(0.09) == Bucket::kSufficient);
  CHECK(bucket_of(0.1199999) == Bucket::kSufficient);
  CHECK(bucket_of(0.12) == Bucket::kInsufficient);
  CHECK(bucket_of(25.0) == Bucket::kInsufficient);
}

TEST(EvalBuckets, Names) {
  STRCMP_EQUAL("very good", bucket_name(Bucket::kVeryGood));
  STRCMP_EQUAL("insufficient", bucket_name(Bucket::kInsufficient));
  STRCMP_EQUAL("p3", point_name(2));
}

TEST_GROUP(EvalSequenceScore){};

TEST(EvalSequenceScore, MeanPerPointOverScoredFrames) {
  SequenceScorer scorer("s");
  const LimbPoints truth0 = points(0, 1, 2);
  const LimbPoints truth1 = LimbPoints{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  // Frame 0: errors 0.01, 0.02, 0.03 (along x). Frame 1: p1 off by (0.03, 0.04, 0) = 0.05,
  // p2 exact, p3 off by 0.09 along z.
  scorer.add_frame(points(0.01, 1.02, 2.03), true, &truth0);
  scorer.add_frame(LimbPoints{Vec3(0.03, 0.04, 0), Vec3(1, 0, 0), Vec3(2, 0, 0.09)}, true, &truth1);
  const SequenceScore s = scorer.result();
  STRCMP_EQUAL("s", s.name.c_str());
  LONGS_EQUAL(2, s.frames);
  LONGS_EQUAL(2, s.scored_frames);
  LONGS_EQUAL(0, s.lost_frames);
  DOUBLES_EQUAL(0.03, s.mean_error_m[0], 1e-12);
  DOUBLES_EQUAL(0.01, s.mean_error_m[1], 1e-12);
  DOUBLES_EQUAL(0.06, s.mean_error_m[2], 1e-12);
  DOUBLES_EQUAL(0.05, s.max_error_m[0], 1e-12);
  DOUBLES_EQUAL(0.09, s.max_error_m[2], 1e-12);
}

TEST(EvalSequenceScore, FramesWithoutGroundTruthAreTrackedNotScored) {
  GroundTruth truth;
  CHECK(truth.add(0, points(0, 0, 0)));
  CHECK(truth.add(3, points(1, 1, 1)));
  CHECK_FALSE(truth.add(3, points(1, 1, 1)));  // frames must increase strictly
  CHECK_FALSE(truth.add(2, points(1, 1, 1)));
  LONGS_EQUAL(2, truth.size());
  CHECK(truth.at(1) == nullptr);
  CHECK(truth.at(4) == nullptr);
  CHECK(truth.at(-1) == nullptr);
  DOUBLES_EQUAL(1.0, truth.at(3)->p2.x(), 0);

  SequenceScorer scorer("sparse");
  // Frames 1 and 2 are far off but have no ground truth: they count as tracked (and lost), not in
  // the mean.
  for (int frame = 0; frame < 4; ++frame) {
    const bool off = frame == 1 || frame == 2;
    const double base = frame == 3 ? 1.0 : 0.0;
    scorer.add_frame(off ? points(9, 9, 9) : points(base + 0.02, base + 0.04, base),
                     /*pose_valid=*/!off, truth.at(frame));
  }
  const SequenceScore s = scorer.result();
  LONGS_EQUAL(4, s.frames);
  LONGS_EQUAL(2, s.scored_frames);
  LONGS_EQUAL(2, s.lost_frames);
  DOUBLES_EQUAL(0.02, s.mean_error_m[0], 1e-12);
  DOUBLES_EQUAL(0.04, s.mean_error_m[1], 1e-12);
  DOUBLES_EQUAL(0.0, s.mean_error_m[2], 1e-12);
  CHECK(s.bucket(0) == Bucket::kVeryGood);
  CHECK(s.bucket(1) == Bucket::kGood);
}

TEST(EvalSequenceScore, LostFramesAreScoredWithTheReportedEstimate) {
  SequenceScorer scorer("lost");
  const LimbPoints truth = points(0, 0, 0);
  scorer.add_frame(points(0, 0, 0), true, &truth);
  scorer.add_frame(points(0.3, 0.3, 0.3), false, &truth);
  const SequenceScore s = scorer.result();
  LONGS_EQUAL(1, s.lost_frames);
  DOUBLES_EQUAL(0.15, s.mean_error_m[0], 1e-12);
  CHECK(s.bucket(0) == Bucket::kInsufficient);
}

TEST(EvalSequenceScore, NoGroundTruthAtAllIsUnscored) {
  SequenceScorer scorer("none");
  scorer.add_frame(points(0, 0, 0), true, nullptr);
  const SequenceScore s = scorer.result();
  CHECK_FALSE(s.scored());
  LONGS_EQUAL(1, s.frames);
  const Summary summary = summarise({s});
  LONGS_EQUAL(0, summary.pairs);
  DOUBLES_EQUAL(0.0, summary.recognition_rate, 0);
}

TEST_GROUP(EvalSummary){};

TEST(EvalSummary, BucketsPerPointAndRecognitionRate) {
  // Three sequences, nine pairs, two of them insufficient: rate 7/9.
  const std::vector<SequenceScore> runs = {scored("a", 0.01, 0.03, 0.2),
                                           scored("b", 0.02, 0.07, 0.10),
                                           scored("c", 0.12, 0.05, 0.0)};
  const Summary s = summarise(runs);
  LONGS_EQUAL(3, s.scored_sequences);
  LONGS_EQUAL(9, s.pairs);
  LONGS_EQUAL(2, s.insufficient_pairs);
  DOUBLES_EQUAL(7.0 / 9.0, s.recognition_rate, 1e-12);
  // p1: 0.01, 0.02 very good; 0.12 insufficient.
  LONGS_EQUAL(2, s.buckets[0][0]);
  LONGS_EQUAL(1, s.buckets[0][4]);
  // p2: 0.03 good, 0.07 satisfactory, 0.05 good.
  LONGS_EQUAL(0, s.buckets[1][0]);
  LONGS_EQUAL(2, s.buckets[1][1]);
  LONGS_EQUAL(1, s.buckets[1][2]);
  // p3: 0.2 insufficient, 0.10 sufficient, 0.0 very good.
  LONGS_EQUAL(1, s.buckets[2][0]);
  LONGS_EQUAL(1, s.buckets[2][3]);
  LONGS_EQUAL(1, s.buckets[2][4]);
  for (int p = 0; p < kPointCount; ++p) {
    int total = 0;
    for (int b = 0; b < kBucketCount; ++b) total += s.buckets[p][b];
    LONGS_EQUAL(3, total);
  }
}

TEST(EvalSummary, AllGoodIsOne) {
  const Summary s = summarise({scored("a", 0.0, 0.0, 0.0)});
  DOUBLES_EQUAL(1.0, s.recognition_rate, 0);
}

TEST_GROUP(EvalMedian){};

TEST(EvalMedian, OddEvenEmpty) {
  DOUBLES_EQUAL(0.0, median({}), 0);
  DOUBLES_EQUAL(5.0, median({5.0}), 0);
  DOUBLES_EQUAL(2.0, median({3.0, 1.0, 2.0}), 0);
  DOUBLES_EQUAL(2.5, median({4.0, 1.0, 3.0, 2.0}), 0);
  DOUBLES_EQUAL(7.0, median({9.0, 7.0, 7.0, 1.0, 100.0}), 0);
}
