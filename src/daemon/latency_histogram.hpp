// Latency from capture to publish: a fixed histogram of 10 us bins up to 1 s (and one overflow
// bin), written by the output thread and read by the status line, so median, 99th percentile and
// maximum cost no heap and no lock.
#pragma once

#include <atomic>
#include <cstdint>

namespace moccd {
namespace daemon {

struct LatencySummary {
  std::uint64_t count = 0;
  double median_ms = 0;
  double p99_ms = 0;
  double max_ms = 0;
};

class LatencyHistogram {
 public:
  static constexpr std::uint64_t kBinNs = 10000;
  static constexpr int kBins = 100000;  // 10 us x 100000 = 1 s; later ones go to the last bin

  void record(std::uint64_t latency_ns);
  // Percentiles are the upper edge of their bin (at most 10 us pessimistic); max is exact.
  LatencySummary summary() const;

 private:
  std::atomic<std::uint32_t> bins_[kBins] = {};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::uint64_t> max_ns_{0};
};

}  // namespace daemon
}  // namespace moccd
