#include "peral/metrics/completeness_series.hpp"

namespace peral::metrics {

double CompletenessSeries::total_at(double t) const {
  double v = -1.0;
  for (const auto& s : samples_) {
    if (s.t > t) break;
    v = s.total;
  }
  return v;
}

}  // namespace peral::metrics
