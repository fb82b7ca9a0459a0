#pragma once
// The reference trajectory x*(tau) as the planner publishes it (tau = time since its start).
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace peral::metrics {

struct RefPoint {
  double t{0.0};    ///< [s] since trajectory start
  double x{0.0};    ///< [m]
  double y{0.0};    ///< [m]
  double yaw{0.0};  ///< [rad]
};

class ReferencePath {
 public:
  ReferencePath() = default;
  /// `start` is the host time [s] at which tau = 0; samples must be sorted by t.
  ReferencePath(double start, std::vector<RefPoint> samples);

  bool empty() const { return samples_.size() < 2; }
  double start() const { return start_; }
  double duration() const { return empty() ? 0.0 : samples_.back().t - samples_.front().t; }
  /// x*(host time t), linearly interpolated; nullopt before the start or after the end.
  std::optional<Eigen::Vector2d> at(double t) const;
  /// Progress along the trajectory in [0,1] at host time t (by time), clamped.
  double progress(double t) const;
  const std::vector<RefPoint>& samples() const { return samples_; }

 private:
  double start_{0.0};
  std::vector<RefPoint> samples_;
};

}  // namespace peral::metrics
