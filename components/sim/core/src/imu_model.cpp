#include "peral/sim/imu_model.hpp"

#include <cmath>

namespace peral::sim {

ImuModel::ImuModel(ImuConfig cfg, Rng rng) : cfg_(cfg), rng_(rng) {
  bg_ = cfg_.gyro_bias_init * gauss3();
  ba_ = cfg_.accel_bias_init * gauss3();
}

Eigen::Vector3d ImuModel::gauss3() {
  const double x = rng_.gauss(), y = rng_.gauss(), z = rng_.gauss();
  return {x, y, z};
}

ImuSample ImuModel::measure(double t, const Eigen::Vector3d& omega, const Eigen::Vector3d& f) {
  // Discrete-time equivalents of the continuous densities at the sample rate.
  const double dt = 1.0 / cfg_.rate, sq = std::sqrt(cfg_.rate), sdt = std::sqrt(dt);
  ImuSample s;
  s.t = t;
  s.gyro = omega + bg_ + cfg_.gyro_noise_density * sq * gauss3();
  s.accel = f + ba_ + cfg_.accel_noise_density * sq * gauss3();
  bg_ += cfg_.gyro_bias_walk * sdt * gauss3();
  ba_ += cfg_.accel_bias_walk * sdt * gauss3();
  return s;
}

}  // namespace peral::sim
