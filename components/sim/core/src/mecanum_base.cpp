#include "peral/sim/mecanum_base.hpp"

#include <algorithm>
#include <cmath>

namespace peral::sim {

MecanumBase::MecanumBase(MecanumConfig cfg, Rng rng) : cfg_(cfg), rng_(rng) {}

void MecanumBase::set_command(double left, double right) {
  if (!std::isfinite(left) || !std::isfinite(right)) left = right = 0.0;
  cmd_v_ = 0.5 * cfg_.command_radius * (left + right);
  cmd_w_ = cfg_.command_radius * (right - left) / cfg_.command_track;
}

namespace {
/// The wheels' kinematic (v, omega) as the command convention's left/right speeds.
double command_wheel(const MecanumConfig& c, double wl, double wr, double side) {
  const double v = 0.5 * c.wheel_radius * (wl + wr),
               w = c.wheel_radius * (wr - wl) / (2.0 * (c.half_wheelbase + c.half_track));
  return (v + side * 0.5 * w * c.command_track) / c.command_radius;
}
}  // namespace

double MecanumBase::wheel_left() const {
  return command_wheel(cfg_, wl_, wr_, -1.0);
}
double MecanumBase::wheel_right() const {
  return command_wheel(cfg_, wl_, wr_, 1.0);
}

double MecanumBase::max_slope() const {
  return std::atan(cfg_.friction / std::sqrt(2.0));
}

void MecanumBase::step(double dt, double slope) {
  constexpr double g = 9.81;
  const double r = cfg_.wheel_radius, k = cfg_.half_wheelbase + cfg_.half_track;
  // 1. Mecanum inverse kinematics (no strafing): both wheels of a side turn at the same speed;
  //    the board drops set points below the motors' start speed and clamps at the no-load speed.
  const double lim = cfg_.max_wheel_speed;
  auto shape = [&](double u) {
    return std::abs(u) < cfg_.deadband ? 0.0 : std::clamp(u, -lim, lim);
  };
  const double tl = shape((cmd_v_ - cmd_w_ * k) / r), tr = shape((cmd_v_ + cmd_w_ * k) / r);
  // 2. Wheel speed loops: exact first-order lag.
  const double a = 1.0 - std::exp(-dt / std::max(cfg_.motor_lag, 1e-4));
  wl_ += a * (tl - wl_);
  wr_ += a * (tr - wr_);
  // 3. Roller slip: the rollers deliver η of r w, with a slow random variation (Ornstein-Uhlenbeck,
  // 1 s).
  slip_ += -slip_ * dt + cfg_.slip_variation * std::sqrt(2.0 * dt) * rng_.gauss();
  const double eta = cfg_.roller_efficiency * (1.0 + slip_);
  const double v_roll = eta * 0.5 * r * (wl_ + wr_);
  // 4. Traction-limited contact: the body follows the rollers with a stiff coupling whose force
  //    is at most mu N cos 45 deg; gravity along the slope acts on the body.
  const double m = cfg_.mass, n = m * g * std::cos(slope);
  const double f_max = cfg_.friction * n / std::sqrt(2.0);
  const double f_need = m * (v_roll - v_) / std::max(cfg_.contact_stiffness, dt);
  const double f = std::clamp(f_need, -f_max, f_max);
  limited_ = std::abs(f_need) > f_max;
  const double v0 = v_;
  const double roll = std::abs(v_) > 1e-4 ? cfg_.rolling_coeff * n * (v_ > 0 ? 1 : -1) : 0.0;
  v_ += dt * (f - m * g * std::sin(slope) - roll) / m;
  // Yaw: kinematic times the scrub efficiency (turning in place needs no traction along the slope).
  w_ = cfg_.yaw_efficiency * (1.0 + slip_) * r * (wr_ - wl_) / (2.0 * k);
  const double ym = yaw + 0.5 * w_ * dt;
  x += v_ * std::cos(slope) * std::cos(ym) * dt;
  y += v_ * std::cos(slope) * std::sin(ym) * dt;
  yaw += w_ * dt;
  distance += std::abs(v_) * dt;
  // 5. Body pitch from load transfer on the tyres: theta = m a h / (4 k L_x^2), nose up when
  //    accelerating forward (the rear tyres compress). Quasi-static: the tyre mode is ~20 Hz.
  const double acc = (v_ - v0) / dt;
  pitch_ = m * acc * cfg_.com_height /
           (4.0 * cfg_.tyre_stiffness * cfg_.half_wheelbase * cfg_.half_wheelbase);
  // 6. Power: the traction force on four wheels, copper losses, no regeneration.
  const double tw = 0.25 * f * r / std::max(eta, 1e-3);
  auto motor = [&](double t, double u) {
    const double i = t / cfg_.motor_kt;
    return std::max(0.0, t * u + i * i * cfg_.motor_resistance);
  };
  power_ = 2.0 * (motor(tw, wl_) + motor(tw, wr_));
}

}  // namespace peral::sim
