#include "peral/metrics/tracking_error.hpp"

#include <algorithm>
#include <cmath>

namespace peral::metrics {

std::optional<double> TrackingError::add(const ReferencePath& ref, double t,
                                         const Eigen::Vector3d& truth) {
  const auto x = ref.at(t);
  if (!x) return std::nullopt;
  const double e = (truth.head<2>() - *x).norm();
  sum_ += e;
  sum_sq_ += e * e;
  max_ = std::max(max_, e);
  ++n_;
  return e;
}

TrackingErrorResult TrackingError::result() const {
  TrackingErrorResult r;
  r.samples = n_;
  if (n_ == 0) return r;
  r.mean = sum_ / static_cast<double>(n_);
  r.rms = std::sqrt(sum_sq_ / static_cast<double>(n_));
  r.max = max_;
  return r;
}

}  // namespace peral::metrics
