#pragma once
// 6-axis IMU measurement model (MID360's built-in IMU): white noise + bias random walk on
// gyro and accelerometer. The accelerometer reads specific force f = R^T (a - g): at rest
// with z up it reads +9.81 on z.
#include <Eigen/Core>

#include "peral/sim/rng.hpp"

namespace peral::sim {

struct ImuConfig {
  double rate{200.0};                  ///< [Hz]
  double gyro_noise_density{1.7e-4};   ///< [rad/s/sqrt(Hz)]
  double accel_noise_density{2.0e-3};  ///< [m/s^2/sqrt(Hz)]
  double gyro_bias_walk{2.0e-5};       ///< [rad/s^2/sqrt(Hz)]
  double accel_bias_walk{3.0e-4};      ///< [m/s^3/sqrt(Hz)]
  double gyro_bias_init{1.0e-3};       ///< [rad/s] 1-sigma initial bias per axis
  double accel_bias_init{0.02};        ///< [m/s^2] 1-sigma initial bias per axis
  double gravity{9.81};                ///< [m/s^2]
  // Placement of the IMU chip on its mount frame (the LiDAR frame, or the base on `rotating`).
  // Default: at the mount origin, axes aligned (the MID360's real chip sits at (11.0, 23.29,
  // -44.12) mm in its point-cloud frame, Livox Mid-360 User Manual v1.0 p. 12; set it to test
  // the odometry's extrinsics). The measured rate and specific force are the chip's own.
  Eigen::Vector3d lever_arm{Eigen::Vector3d::Zero()};  ///< [m] IMU origin in the mount frame
  Eigen::Vector3d rpy{
      Eigen::Vector3d::Zero()};  ///< [rad] IMU axes in the mount frame (roll, pitch, yaw; ZYX)
  double time_offset{0.0};       ///< [s] IMU stamp minus true (LiDAR-clock) time of the sample
};

struct ImuSample {
  double t{0};                                     ///< [s]
  Eigen::Vector3d gyro{Eigen::Vector3d::Zero()};   ///< [rad/s] sensor frame
  Eigen::Vector3d accel{Eigen::Vector3d::Zero()};  ///< [m/s^2] specific force, sensor frame
};

class ImuModel {
 public:
  ImuModel(ImuConfig cfg, Rng rng);
  /// One sample from the true body rate and specific force (sensor frame); advances the biases.
  ImuSample measure(double t, const Eigen::Vector3d& omega, const Eigen::Vector3d& specific_force);
  const Eigen::Vector3d& gyro_bias() const { return bg_; }
  const Eigen::Vector3d& accel_bias() const { return ba_; }
  const ImuConfig& config() const { return cfg_; }

 private:
  Eigen::Vector3d gauss3();
  ImuConfig cfg_;
  Rng rng_;
  Eigen::Vector3d bg_, ba_;
};

}  // namespace peral::sim
