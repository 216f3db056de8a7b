#include "moccd/eval/scoring.hpp"

#include <algorithm>

namespace moccd {
namespace eval {

Bucket bucket_of(double mean_distance_m) {
  // Written as "below the next edge" so that a non-finite distance (a diverged estimate) falls
  // through to insufficient.
  for (int b = 0; b + 1 < kBucketCount; ++b) {
    if (mean_distance_m < kBucketLowerEdge[b + 1]) return static_cast<Bucket>(b);
  }
  return Bucket::kInsufficient;
}

const char* bucket_name(Bucket bucket) {
  switch (bucket) {
    case Bucket::kVeryGood: return "very good";
    case Bucket::kGood: return "good";
    case Bucket::kSatisfactory: return "satisfactory";
    case Bucket::kSufficient: return "sufficient";
    case Bucket::kInsufficient: return "insufficient";
  }
  return "?";
}

const char* point_name(int point) {
  static const char* const kNames[kPointCount] = {"p1", "p2", "p3"};
  return point >= 0 && point < kPointCount ? kNames[point] : "?";
}

bool GroundTruth::add(int frame, const LimbPoints& points) {
  if (!frames_.empty() && frame <= frames_.back()) return false;
  frames_.push_back(frame);
  points_.push_back(points);
  return true;
}

const LimbPoints* GroundTruth::at(int frame) const {
  const auto it = std::lower_bound(frames_.begin(), frames_.end(), frame);
  if (it == frames_.end() || *it != frame) return nullptr;
  return &points_[static_cast<std::size_t>(it - frames_.begin())];
}

void SequenceScorer::add_frame(const LimbPoints& estimate, bool pose_valid,
                               const LimbPoints* truth) {
  ++score_.frames;
  if (!pose_valid) ++score_.lost_frames;
  if (truth == nullptr) return;
  ++score_.scored_frames;
  const Vec3* estimated[kPointCount] = {&estimate.p1, &estimate.p2, &estimate.p3};
  const Vec3* actual[kPointCount] = {&truth->p1, &truth->p2, &truth->p3};
  for (int p = 0; p < kPointCount; ++p) {
    const double d = (*estimated[p] - *actual[p]).norm();
    sum_m_[p] += d;
    score_.max_error_m[p] = std::max(score_.max_error_m[p], d);
  }
}

SequenceScore SequenceScorer::result() const {
  SequenceScore s = score_;
  for (int p = 0; p < kPointCount; ++p) {
    s.mean_error_m[p] = s.scored_frames > 0 ? sum_m_[p] / s.scored_frames : 0.0;
  }
  return s;
}

Summary summarise(const std::vector<SequenceScore>& sequences) {
  Summary summary;
  for (const SequenceScore& s : sequences) {
    if (!s.scored()) continue;
    ++summary.scored_sequences;
    for (int p = 0; p < kPointCount; ++p) {
      const Bucket b = s.bucket(p);
      ++summary.buckets[p][static_cast<int>(b)];
      ++summary.pairs;
      if (b == Bucket::kInsufficient) ++summary.insufficient_pairs;
    }
  }
  if (summary.pairs > 0) {
    summary.recognition_rate =
        static_cast<double>(summary.pairs - summary.insufficient_pairs) / summary.pairs;
  }
  return summary;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace eval
}  // namespace moccd
