#include "latency_histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace peral::host {

// Bucket b = 16 * octave + sub: octave = floor(log2 ns), sub = the next 4 bits below the top one.
// Values below 16 ns get exact buckets.
int LatencyHistogram::bucket(std::int64_t ns) {
  if (ns < kSub) return static_cast<int>(std::max<std::int64_t>(ns, 0));
  const auto u = static_cast<std::uint64_t>(ns);
  const int octave = static_cast<int>(std::bit_width(u)) - 1;  // >= 4
  const int sub = static_cast<int>((u >> (octave - 4)) & (kSub - 1));
  return std::min(octave * kSub + sub, kSub * kOctaves - 1);
}

std::int64_t LatencyHistogram::upper_bound(int b) {
  if (b < kSub) return b;
  const int octave = b / kSub, sub = b % kSub;
  return ((std::int64_t{kSub} + sub + 1) << (octave - 4)) - 1;
}

void LatencyHistogram::add(std::int64_t ns) {
  ++n_[static_cast<std::size_t>(bucket(ns))];
  ++count_;
  max_ = std::max(max_, ns);
}

std::int64_t LatencyHistogram::percentile(double q) const {
  if (count_ == 0) return 0;
  const auto rank =
      static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < n_.size(); ++b) {
    seen += n_[b];
    if (seen < std::max<std::uint64_t>(rank, 1)) continue;
    if (b + 1 == n_.size()) return max_;  // the last bucket also holds everything beyond it
    return std::min(upper_bound(static_cast<int>(b)), max_);
  }
  return max_;
}

}  // namespace peral::host
