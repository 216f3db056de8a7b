// Scoring of a tracking run as the paper's section 5.2 and dataset-format.md define it: per
// sequence and point (p1 elbow, p2 wrist, p3 fingertip) the mean Euclidean distance to the ground
// truth over the frames that have ground truth, each (sequence, point) pair in one of five
// buckets, and the recognition rate, the share of pairs that are not insufficient.
// Host-side evaluation code: it allocates freely.
#pragma once

#include <string>
#include <vector>

#include "moccd/types.hpp"

namespace moccd {
namespace eval {

inline constexpr int kPointCount = 3;   // p1, p2, p3
inline constexpr int kBucketCount = 5;  // very good .. insufficient

enum class Bucket : int { kVeryGood = 0, kGood, kSatisfactory, kSufficient, kInsufficient };

// Lower edges of the buckets in metres; a bucket holds [edge, next edge).
inline constexpr double kBucketLowerEdge[kBucketCount] = {0.0, 0.03, 0.06, 0.09, 0.12};

Bucket bucket_of(double mean_distance_m);
const char* bucket_name(Bucket bucket);  // "very good", "good", ...
const char* point_name(int point);       // "p1", "p2", "p3"

// The ground truth of one sequence: rows may be sparse, frames must increase strictly.
class GroundTruth {
 public:
  // false when frame does not come after the previous row's frame.
  bool add(int frame, const LimbPoints& points);
  // The points of that frame, or nullptr when the frame has no ground truth.
  const LimbPoints* at(int frame) const;
  std::size_t size() const { return frames_.size(); }

 private:
  std::vector<int> frames_;
  std::vector<LimbPoints> points_;
};

// What a run of one sequence amounts to.
struct SequenceScore {
  std::string name;
  int frames = 0;         // frames tracked
  int scored_frames = 0;  // frames with ground truth
  int lost_frames = 0;    // frames the method reported no valid pose for
  double mean_error_m[kPointCount] = {0, 0, 0};  // meaningful when scored_frames > 0
  double max_error_m[kPointCount] = {0, 0, 0};

  bool scored() const { return scored_frames > 0; }
  Bucket bucket(int point) const { return bucket_of(mean_error_m[point]); }
};

// Collects one sequence frame by frame.
class SequenceScorer {
 public:
  explicit SequenceScorer(std::string name) { score_.name = std::move(name); }

  // Every tracked frame. `estimate` is the method's reported points, valid pose or not: the paper
  // scores the estimate at every time step. truth is nullptr for a frame without ground truth.
  void add_frame(const LimbPoints& estimate, bool pose_valid, const LimbPoints* truth);

  SequenceScore result() const;

 private:
  SequenceScore score_;
  double sum_m_[kPointCount] = {0, 0, 0};
};

// The histogram of a run over its sequences, the way figures 7 to 12 show it.
struct Summary {
  int buckets[kPointCount][kBucketCount] = {};  // counts of sequences per point and bucket
  int scored_sequences = 0;  // sequences with ground truth; the others are not in the counts
  int pairs = 0;             // scored (sequence, point) pairs: 3 * scored_sequences
  int insufficient_pairs = 0;
  // Share of pairs not insufficient, 0..1; 0 when nothing was scored.
  double recognition_rate = 0;
};

Summary summarise(const std::vector<SequenceScore>& sequences);

// Median of the values (the mean of the two middle ones for an even count); 0 when empty.
double median(std::vector<double> values);

}  // namespace eval
}  // namespace moccd
