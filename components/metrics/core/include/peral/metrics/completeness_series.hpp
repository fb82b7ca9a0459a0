#pragma once
// Map completeness over time, as map/stats reports it.
#include <vector>

namespace peral::metrics {

struct CompletenessSample {
  double t{0.0};             ///< [s] since run start
  double total{-1.0};        ///< [0..1], -1 without reference
  double near_ground{-1.0};  ///< [0..1], -1 without reference
  unsigned occupied{0};
};

class CompletenessSeries {
 public:
  void add(const CompletenessSample& s) { samples_.push_back(s); }
  bool empty() const { return samples_.empty(); }
  /// Last sample (the final map), or a sample with -1 values when nothing arrived.
  CompletenessSample last() const { return empty() ? CompletenessSample{} : samples_.back(); }
  /// Completeness at time t (last sample at or before t), -1 before the first.
  double total_at(double t) const;
  const std::vector<CompletenessSample>& samples() const { return samples_; }

 private:
  std::vector<CompletenessSample> samples_;
};

}  // namespace peral::metrics
