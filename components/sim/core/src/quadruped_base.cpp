#include "peral/sim/quadruped_base.hpp"

#include <algorithm>
#include <cmath>

namespace peral::sim {

QuadrupedBase::QuadrupedBase(QuadrupedConfig cfg, Rng rng) : cfg_(cfg) {
  phase_ = 2.0 * M_PI * rng.uniform();
}

void QuadrupedBase::set_command(double left, double right) {
  if (!std::isfinite(left) || !std::isfinite(right)) left = right = 0.0;
  cmd_v_ = std::clamp(0.5 * cfg_.command_radius * (left + right), -cfg_.max_speed, cfg_.max_speed);
  cmd_w_ = std::clamp(cfg_.command_radius * (right - left) / cfg_.command_track, -cfg_.max_yaw_rate,
                      cfg_.max_yaw_rate);
}

void QuadrupedBase::step(double dt, double slope) {
  // 1. Velocity tracking: first-order lag, acceleration limited; no progress up a too steep slope.
  const double a = 1.0 - std::exp(-dt / std::max(cfg_.velocity_lag, 1e-4));
  double target = cmd_v_;
  if (slope > cfg_.max_slope && target > 0) target = 0;
  const double dv = std::clamp(a * (target - v_), -cfg_.max_accel * dt, cfg_.max_accel * dt);
  v_ += dv;
  w_ += a * (cmd_w_ - w_);
  const double ym = yaw + 0.5 * w_ * dt;
  x += v_ * std::cos(slope) * std::cos(ym) * dt;
  y += v_ * std::cos(slope) * std::sin(ym) * dt;
  yaw += w_ * dt;
  distance += std::abs(v_) * dt;
  // 2. Trot: the gait runs while the robot moves or turns; amplitudes grow with speed.
  const double activity = std::min(1.0, std::hypot(v_, 0.2 * w_) / cfg_.gait_speed);
  if (activity > 1e-3)
    phase_ = std::fmod(phase_ + 2.0 * M_PI * cfg_.gait_frequency * dt, 2.0 * M_PI);
  dz_ = activity * cfg_.bob_amplitude * std::cos(2.0 * phase_);
  roll_ = activity * cfg_.roll_amplitude * std::sin(phase_);
  pitch_ = activity * cfg_.pitch_amplitude * std::sin(phase_ + 0.5 * M_PI);
  // 3. Power: standing power plus cost of transport (no regeneration).
  constexpr double g = 9.81;
  power_ = cfg_.standing_power + cfg_.cost_of_transport * cfg_.mass * g * std::abs(v_) +
           std::max(0.0, cfg_.mass * g * std::sin(slope) * v_);
}

}  // namespace peral::sim
