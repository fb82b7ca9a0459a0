#include "peral/soak/latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace peral::soak {

Percentiles LatencyStats::percentiles() const {
  Percentiles p;
  p.count = v_.size();
  if (v_.empty()) return p;
  std::vector<double> s = v_;
  std::sort(s.begin(), s.end());
  auto rank = [&](double q) {
    return s[std::min(s.size() - 1,
                      static_cast<std::size_t>(std::ceil(q * static_cast<double>(s.size()))) - 1)];
  };
  p.p50 = rank(0.50);
  p.p90 = rank(0.90);
  p.p99 = rank(0.99);
  p.max = s.back();
  return p;
}

}  // namespace peral::soak
