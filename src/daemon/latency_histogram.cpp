#include "daemon/latency_histogram.hpp"

namespace moccd {
namespace daemon {

void LatencyHistogram::record(std::uint64_t latency_ns) {
  std::uint64_t bin = latency_ns / kBinNs;
  if (bin >= static_cast<std::uint64_t>(kBins)) bin = kBins - 1;
  bins_[bin].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  // One writer: a plain compare is enough.
  if (latency_ns > max_ns_.load(std::memory_order_relaxed))
    max_ns_.store(latency_ns, std::memory_order_relaxed);
}

LatencySummary LatencyHistogram::summary() const {
  LatencySummary s;
  s.count = count_.load(std::memory_order_relaxed);
  s.max_ms = static_cast<double>(max_ns_.load(std::memory_order_relaxed)) * 1e-6;
  if (s.count == 0) return s;
  // Ranks of the median and the 99th percentile (nearest-rank definition).
  const std::uint64_t median_rank = (s.count + 1) / 2;
  const std::uint64_t p99_rank = (s.count * 99 + 99) / 100;
  std::uint64_t seen = 0;
  bool have_median = false;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[b].load(std::memory_order_relaxed);
    const double upper_ms = static_cast<double>((static_cast<std::uint64_t>(b) + 1) * kBinNs) * 1e-6;
    if (!have_median && seen >= median_rank) {
      s.median_ms = upper_ms;
      have_median = true;
    }
    if (seen >= p99_rank) {
      s.p99_ms = upper_ms;
      break;
    }
  }
  // The bins are read while the writer goes on: never report a percentile above the maximum.
  if (s.median_ms > s.max_ms) s.median_ms = s.max_ms;
  if (s.p99_ms > s.max_ms) s.p99_ms = s.max_ms;
  return s;
}

}  // namespace daemon
}  // namespace moccd
