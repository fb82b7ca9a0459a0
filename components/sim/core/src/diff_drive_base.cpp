#include "peral/sim/diff_drive_base.hpp"

#include <algorithm>
#include <cmath>

namespace peral::sim {

DiffDriveBase::DiffDriveBase(DiffDriveConfig cfg) : cfg_(cfg) {}

void DiffDriveBase::set_command(double left, double right) {
  const double lim = cfg_.max_wheel_speed;
  cmd_left_ = std::isfinite(left) ? std::clamp(left, -lim, lim) : 0.0;
  cmd_right_ = std::isfinite(right) ? std::clamp(right, -lim, lim) : 0.0;
}

void DiffDriveBase::step(double dt, double slope) {
  // Exact discretisation of the first-order lag, then midpoint integration of the pose.
  const double a = 1.0 - std::exp(-dt / std::max(cfg_.motor_lag, 1e-4));
  const double v0 = speed(), w0 = yaw_rate();
  u_left_ += a * (cmd_left_ - u_left_);
  u_right_ += a * (cmd_right_ - u_right_);
  const double v = 0.5 * (v0 + speed()), w = 0.5 * (w0 + yaw_rate());
  const double ym = yaw + 0.5 * w * dt;
  x += v * std::cos(slope) * std::cos(ym) * dt;
  y += v * std::cos(slope) * std::sin(ym) * dt;
  yaw += w * dt;
  distance += std::abs(v) * dt;
  // Power: traction force for acceleration, rolling resistance and slope, split over two wheels.
  const double g = 9.81, acc = (speed() - v0) / dt;
  const double force = cfg_.mass * (acc + g * std::sin(slope)) + cfg_.rolling_coeff * cfg_.mass * g * (v >= 0 ? 1 : -1);
  const double tw = 0.5 * force * cfg_.wheel_radius;
  auto motor = [&](double t, double u) {
    const double i = t / cfg_.motor_kt;
    return std::max(0.0, t * u + i * i * cfg_.motor_resistance);
  };
  power_ = (std::abs(v) > 1e-6 || std::abs(acc) > 1e-6) ? motor(tw, u_left_) + motor(tw, u_right_) : 0.0;
}

}  // namespace peral::sim
