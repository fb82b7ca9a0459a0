#pragma once
// Initialises gravity direction and gyro bias from a stationary IMU interval.
#include <optional>
#include <vector>

#include "peral/odometry/types.hpp"

namespace peral::odometry {

struct ImuInitConfig {
  double duration{0.5};       ///< [s] stationary interval to average
  double max_gyro_std{0.02};  ///< [rad/s] above this the interval is not stationary
  double max_acc_std{0.15};   ///< [m/s^2] above this the interval is not stationary
  double gravity{9.81};       ///< [m/s^2] local gravity magnitude
};

struct ImuInitResult {
  Eigen::Matrix3d R_tilt;  ///< roll/pitch that aligns the mean specific force with world +z (yaw 0)
  Eigen::Vector3d bg;      ///< [rad/s]
  Eigen::Vector3d ba;      ///< [m/s^2] only the component along gravity is observable
  double t{0};             ///< [s] last sample used
};

class ImuInitializer {
 public:
  explicit ImuInitializer(ImuInitConfig cfg = {}) : cfg_(cfg) {}
  /// Feed samples; returns the result once a stationary window of `duration` is complete.
  std::optional<ImuInitResult> add(const ImuSample& s);
  int restarts() const { return restarts_; }  ///< windows rejected as moving

 private:
  ImuInitConfig cfg_;
  std::vector<ImuSample> window_;
  int restarts_{0};
};

}  // namespace peral::odometry
