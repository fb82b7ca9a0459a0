#pragma once
// Fixed-size log-scale histogram of durations: 16 buckets per power of two from 1 ns to ~18 min
// (relative error <= 4.5 %), so percentiles of a run of any length cost 5 kB and no
// allocation per sample. The maximum is exact.
#include <array>
#include <cstdint>

namespace peral::host {

class LatencyHistogram {
 public:
  void add(std::int64_t ns);
  std::uint64_t count() const { return count_; }
  std::int64_t max() const { return max_; }
  /// Smallest bucket bound below which a fraction `q` (0..1) of the samples lie; 0 when empty.
  std::int64_t percentile(double q) const;

 private:
  static constexpr int kSub = 16;  // buckets per octave
  static constexpr int kOctaves = 40;
  static int bucket(std::int64_t ns);
  static std::int64_t upper_bound(int bucket);
  std::array<std::uint64_t, kSub * kOctaves> n_{};
  std::uint64_t count_{0};
  std::int64_t max_{0};
};

}  // namespace peral::host
