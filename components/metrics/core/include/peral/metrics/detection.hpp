#pragma once
// Ground-target detection metrics: detected or not, time to first detection, position error.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace peral::metrics {

struct DetectionConfig {
  Eigen::Vector3d truth{Eigen::Vector3d::Zero()};  ///< [m] true target centroid
  double radius{0.75};                             ///< [m] max planar distance for a match
  bool require_confirmed{true};                    ///< only confirmed targets count
};

struct TargetObservation {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  ///< [m]
  bool confirmed{false};
  std::uint32_t id{0};  ///< detector's track id
};

struct DetectionResult {
  bool detected{false};
  double time_to_detect_s{-1.0};   ///< [s] since run start, -1 if never
  double error_m{-1.0};            ///< [m] planar error of the last matched detection, -1 if never
  std::size_t false_positives{0};  ///< confirmed targets farther than radius (last message)
};

class DetectionTracker {
 public:
  explicit DetectionTracker(DetectionConfig cfg = {}) : cfg_(cfg) {}
  /// One targets message at time t [s since run start] (the full current list).
  void add(double t, const std::vector<TargetObservation>& targets);
  const DetectionResult& result() const { return result_; }

 private:
  DetectionConfig cfg_;
  DetectionResult result_;
};

}  // namespace peral::metrics
