#pragma once
// Tracking error: distance between the true robot position and the reference x*(t), in the
// plane (the reference is planar), over the time the reference is defined.
#include <Eigen/Core>
#include <optional>

#include "peral/metrics/reference_path.hpp"

namespace peral::metrics {

struct TrackingErrorResult {
  double mean{0.0};  ///< [m]
  double max{0.0};   ///< [m]
  double rms{0.0};   ///< [m]
  std::size_t samples{0};
  bool valid() const { return samples > 0; }
};

class TrackingError {
 public:
  /// Add a true position at host time t; returns the error if the reference is defined there.
  std::optional<double> add(const ReferencePath& ref, double t, const Eigen::Vector3d& truth);
  TrackingErrorResult result() const;

 private:
  double sum_{0.0};
  double sum_sq_{0.0};
  double max_{0.0};
  std::size_t n_{0};
};

}  // namespace peral::metrics
