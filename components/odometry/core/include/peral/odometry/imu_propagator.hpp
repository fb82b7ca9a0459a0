#pragma once
// Forward propagation of the nominal state and error covariance through IMU samples.
#include <vector>

#include "peral/odometry/types.hpp"

namespace peral::odometry {

struct ImuNoise {
  double gyro_noise{2e-3};      ///< [rad/s/sqrt(Hz)] gyro white-noise density
  double acc_noise{2e-2};       ///< [m/s^2/sqrt(Hz)] accel white-noise density
  double gyro_bias_walk{2e-5};  ///< [rad/s^2/sqrt(Hz)] gyro bias random walk
  double acc_bias_walk{2e-4};   ///< [m/s^3/sqrt(Hz)] accel bias random walk
};

/// Pose at one instant of a propagation, with the inputs that hold until the next sample
/// (what backward propagation needs to place a point at any time in between).
struct TrajSample {
  double t{0};
  Eigen::Matrix3d R;
  Eigen::Vector3d p, v;
  Eigen::Vector3d omega;  ///< [rad/s] bias-corrected body rate over the following interval
  Eigen::Vector3d acc_w;  ///< [m/s^2] world acceleration over the following interval
};

class ImuPropagator {
 public:
  explicit ImuPropagator(ImuNoise noise = {}) : noise_(noise) {}

  /// Integrate x (and P if given) from x.t to `t_to` with the inputs held constant.
  /// Rotation uses the exact exponential; the world acceleration is evaluated at the
  /// interval's mid-rotation, which keeps constant-rate turns second-order accurate.
  void step(NavState& x, Cov* P, const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc,
            double t_to, std::vector<TrajSample>* traj = nullptr) const;

  const ImuNoise& noise() const { return noise_; }

 private:
  ImuNoise noise_;
};

}  // namespace peral::odometry
