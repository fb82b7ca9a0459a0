#include "peral/sim/sphere_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::sim {

SphereConfig ideal_drive(SphereConfig c) {
  c.deadband = 0;
  c.motor_stall_torque = 0;
  c.firmware_period = 0;
  c.encoder_cpr = 0;
  c.traction_mu = 0;
  return c;
}

SphereDynamics::SphereDynamics(SphereConfig cfg)
    : cfg_(cfg), enc_left_(cfg.encoder_cpr), enc_right_(cfg.encoder_cpr) {
  const double R = cfg_.shell_radius, M = cfg_.shell_mass, m = cfg_.unit_mass,
               l = cfg_.unit_com_offset;
  const double Is = cfg_.shell_inertia > 0 ? cfg_.shell_inertia : 2.0 / 3.0 * M * R * R;
  A_ = Is + (M + m) * R * R;
  B_ = m * R * l;
  C_ = cfg_.unit_inertia + m * l * l;
  // Roll: the two wheels press on the shell a track apart, so the unit cannot roll relative to
  // the shell without sliding both wheels sideways: unit and shell rock together about the
  // contact point (DYNAMICS.md "Roll"). C_roll = I_roll + m l^2; inertia about the contact
  // J(psi) = A - 2 B cos psi + C_roll.
  const double Iroll = cfg_.unit_roll_inertia > 0 ? cfg_.unit_roll_inertia : cfg_.unit_inertia;
  Croll_ = Iroll + m * l * l;
}

double SphereDynamics::shape_command(double u) const {
  // The board does not drive set points below the motors' start speed (their voltage could not
  // break the gearbox friction) and clamps at the no-load speed of the battery voltage.
  if (!std::isfinite(u) || std::abs(u) < cfg_.deadband) return 0.0;
  return std::clamp(u, -cfg_.max_wheel_speed, cfg_.max_wheel_speed);
}

void SphereDynamics::set_command(double left, double right) {
  cmd_left_ = shape_command(left);
  cmd_right_ = shape_command(right);
}

double SphereDynamics::yaw_rate() const {
  return cfg_.wheel_radius / cfg_.wheel_track * (s_.u_right - s_.u_left);
}

double SphereDynamics::normal_force(const SphereState& s) const {
  // Radial load of the unit on its wheels: weight along the unit axis plus the swing's centripetal
  // part.
  return std::max(0.0, cfg_.unit_mass * (cfg_.gravity * std::cos(s.theta) +
                                         cfg_.unit_com_offset * s.theta_dot * s.theta_dot));
}

double SphereDynamics::slip_velocity(double force, double normal, double v) const {
  if (cfg_.traction_mu <= 0 || normal <= 0) return 0.0;
  return force / (cfg_.slip_stiffness * normal) * std::max(std::abs(v), cfg_.slip_min_speed);
}

void SphereDynamics::firmware_tick() {
  // The board's speed loop: encoder counts differenced over one period; torque from the mean
  // wheel-speed error, held until the next tick.
  const double T = cfg_.firmware_period;
  const double u_meas = 0.5 * (enc_left_.sample(T) + enc_right_.sample(T));
  const double u_ref = 0.5 * (s_.u_left + s_.u_right);
  tau_cmd_ = std::clamp(cfg_.speed_loop_gain * (u_ref - u_meas), -cfg_.max_torque, cfg_.max_torque);
}

SphereDynamics::Deriv SphereDynamics::derivative(const SphereState& s, double slope) const {
  const double R = cfg_.shell_radius, m = cfg_.unit_mass, M = cfg_.shell_mass,
               l = cfg_.unit_com_offset;
  const double g = cfg_.gravity, r = cfg_.wheel_radius;
  const double c = std::cos(s.theta - slope), sn = std::sin(s.theta - slope);
  const double rel = s.phi_dot + s.theta_dot;  // shell rate relative to the unit
  // Generalised forces without the motor torque (gravity on the slope, damping, coupling).
  const double rhs1 = B_ * sn * s.theta_dot * s.theta_dot - (M + m) * g * R * std::sin(slope) -
                      cfg_.rolling_resistance * s.phi_dot - cfg_.joint_damping * rel;
  const double rhs2 = -m * g * l * std::sin(s.theta) - cfg_.joint_damping * rel;
  Deriv d{};
  double ddphi = 0, ddtheta = 0, tau = 0, normal = 0;
  bool sliding = false;
  if (cfg_.joint == JointMode::Locked) {
    // Constraint phi'' = -theta'': eliminate the (unknown) joint torque.
    ddtheta = (rhs1 - rhs2) / (-A_ + 2 * B_ * c - C_);
    ddphi = -ddtheta;
    tau = (C_ - B_ * c) * ddtheta - rhs2;
  } else {
    if (cfg_.joint == JointMode::Motor) {
      const double K = cfg_.speed_loop_gain, u_ref = 0.5 * (s.u_left + s.u_right);
      normal = normal_force(s);
      if (cfg_.firmware_period > 0) {
        tau = tau_cmd_;  // held by the board between its ticks
      } else {
        // Continuous loop on the true wheel speed (R rel + v_slip(tau))/r: with linear creep
        // v_slip = tau/R * slip_per_torque, solved for tau.
        const double slip_per_torque =
            cfg_.traction_mu > 0 && normal > 0
                ? std::max(std::abs(R * rel), cfg_.slip_min_speed) / (cfg_.slip_stiffness * normal)
                : 0.0;
        tau = std::clamp(K * (u_ref - R * rel / r) / (1.0 + K * slip_per_torque / (R * r)),
                         -cfg_.max_torque, cfg_.max_torque);
      }
      // Speed-torque line of the two motors when driving (torque along the wheel speed).
      if (cfg_.motor_stall_torque > 0 && tau * rel >= 0) {
        const double lim = 2 * cfg_.motor_stall_torque * R / r *
                           std::max(0.0, 1.0 - std::abs(R * rel / r) / cfg_.max_wheel_speed);
        tau = std::clamp(tau, -lim, lim);
      }
      // Friction between wheels and shell transmits at most mu N (torque mu N R).
      if (cfg_.traction_mu > 0) {
        const double lim = cfg_.traction_mu * normal * R;
        sliding = std::abs(tau) > lim;
        tau = std::clamp(tau, -lim, lim);
      }
    }
    // [A  Bc; Bc  C] [phi''; theta''] = [rhs1 + tau; rhs2 + tau]
    const double det = A_ * C_ - B_ * B_ * c * c;
    const double b1 = rhs1 + tau, b2 = rhs2 + tau;
    ddphi = (C_ * b1 - B_ * c * b2) / det;
    ddtheta = (A_ * b2 - B_ * c * b1) / det;
  }
  const double v = R * s.phi_dot;  // along the slope
  const double wz = r / cfg_.wheel_track * (s.u_right - s.u_left);
  d.dphi = s.phi_dot;
  d.ddphi = ddphi;
  d.dtheta = s.theta_dot;
  d.ddtheta = ddtheta;
  d.dpsi = s.psi_dot;
  // Rigid rocking about the contact, forced by the turn: centripetal acceleration a = v wz acts on
  // each mass at its height (shell R, unit R - l cos psi) and the spinning shell adds the
  // gyroscopic I_s a / R; together (A - B cos psi) a / R, so the COM leans into the turn.
  const double cp = std::cos(s.psi), sp = std::sin(s.psi);
  const double J = A_ - 2 * B_ * cp + Croll_;
  d.ddpsi = ((A_ - B_ * cp) * v * wz / R - m * g * l * sp - B_ * sp * s.psi_dot * s.psi_dot -
             cfg_.roll_damping * s.psi_dot) /
            J;
  d.dyaw = wz;
  d.dx = v * std::cos(slope) * std::cos(s.yaw);
  d.dy = v * std::cos(slope) * std::sin(s.yaw);
  const double T = std::max(cfg_.motor_lag, 1e-4);
  d.dul = (cmd_left_ - s.u_left) / T;
  d.dur = (cmd_right_ - s.u_right) / T;
  d.dwheel = (R * rel + slip_velocity(tau / R, normal, R * rel)) / r;
  d.tau = tau;
  d.sliding = sliding;
  return d;
}

namespace {
SphereState add(const SphereState& s, double h, double dphi, double ddphi, double dth, double ddth,
                double dpsi, double ddpsi, double dyaw, double dx, double dy, double dul,
                double dur, double dwheel) {
  SphereState o = s;
  o.phi += h * dphi;
  o.phi_dot += h * ddphi;
  o.theta += h * dth;
  o.theta_dot += h * ddth;
  o.psi += h * dpsi;
  o.psi_dot += h * ddpsi;
  o.yaw += h * dyaw;
  o.x += h * dx;
  o.y += h * dy;
  o.u_left += h * dul;
  o.u_right += h * dur;
  o.wheel_angle += h * dwheel;
  return o;
}
}  // namespace

void SphereDynamics::step(double dt, double slope) {
  if (cfg_.joint == JointMode::Motor && cfg_.firmware_period > 0) {
    fw_clock_ -= dt;
    if (fw_clock_ <= 1e-12) {
      fw_clock_ += cfg_.firmware_period;
      firmware_tick();
    }
  }
  auto stage = [&](const SphereState& base, const Deriv& k, double h) {
    return add(base, h, k.dphi, k.ddphi, k.dtheta, k.ddtheta, k.dpsi, k.ddpsi, k.dyaw, k.dx, k.dy,
               k.dul, k.dur, k.dwheel);
  };
  const Deriv k1 = derivative(s_, slope);
  const Deriv k2 = derivative(stage(s_, k1, 0.5 * dt), slope);
  const Deriv k3 = derivative(stage(s_, k2, 0.5 * dt), slope);
  const Deriv k4 = derivative(stage(s_, k3, dt), slope);
  auto w = [](double a, double b, double c, double d) { return (a + 2 * b + 2 * c + d) / 6.0; };
  const double half = cfg_.wheel_track / (2 * cfg_.wheel_radius);
  const double left0 = s_.wheel_angle - s_.yaw * half, right0 = s_.wheel_angle + s_.yaw * half;
  s_ = add(s_, dt, w(k1.dphi, k2.dphi, k3.dphi, k4.dphi), w(k1.ddphi, k2.ddphi, k3.ddphi, k4.ddphi),
           w(k1.dtheta, k2.dtheta, k3.dtheta, k4.dtheta),
           w(k1.ddtheta, k2.ddtheta, k3.ddtheta, k4.ddtheta), w(k1.dpsi, k2.dpsi, k3.dpsi, k4.dpsi),
           w(k1.ddpsi, k2.ddpsi, k3.ddpsi, k4.ddpsi), w(k1.dyaw, k2.dyaw, k3.dyaw, k4.dyaw),
           w(k1.dx, k2.dx, k3.dx, k4.dx), w(k1.dy, k2.dy, k3.dy, k4.dy),
           w(k1.dul, k2.dul, k3.dul, k4.dul), w(k1.dur, k2.dur, k3.dur, k4.dur),
           w(k1.dwheel, k2.dwheel, k3.dwheel, k4.dwheel));
  tau_ = w(k1.tau, k2.tau, k3.tau, k4.tau);
  wheel_speed_ = w(k1.dwheel, k2.dwheel, k3.dwheel, k4.dwheel);
  sliding_ = k1.sliding || k4.sliding;
  enc_left_.turn(s_.wheel_angle - s_.yaw * half - left0);
  enc_right_.turn(s_.wheel_angle + s_.yaw * half - right0);

  // Motor electrical power: shell torque splits over both wheels (tau_wheel = tau r / (2 R)),
  // the yaw acceleration adds a differential part; copper losses, no regeneration.
  const double r = cfg_.wheel_radius, R = cfg_.shell_radius;
  const double wz = yaw_rate(), yaw_acc = (wz - prev_yaw_rate_) / dt;
  prev_yaw_rate_ = wz;
  const double t_common = tau_ * r / (2 * R),
               t_diff = cfg_.unit_yaw_inertia * yaw_acc * r / cfg_.wheel_track;
  auto motor = [&](double t, double u) {
    const double i = t / cfg_.motor_kt;
    return std::max(0.0, t * u + i * i * cfg_.motor_resistance);
  };
  power_ = cfg_.idle_power + motor(t_common - t_diff, wheel_left()) +
           motor(t_common + t_diff, wheel_right());
}

double SphereDynamics::energy(double slope) const {
  const double R = cfg_.shell_radius, m = cfg_.unit_mass, M = cfg_.shell_mass,
               l = cfg_.unit_com_offset;
  const double g = cfg_.gravity;
  const double T = 0.5 * A_ * s_.phi_dot * s_.phi_dot +
                   B_ * std::cos(s_.theta - slope) * s_.phi_dot * s_.theta_dot +
                   0.5 * C_ * s_.theta_dot * s_.theta_dot +
                   0.5 * (A_ - 2 * B_ * std::cos(s_.psi) + Croll_) * s_.psi_dot * s_.psi_dot;
  const double V = (M + m) * g * R * s_.phi * std::sin(slope) - m * g * l * std::cos(s_.theta) -
                   m * g * l * std::cos(s_.psi);
  return T + V;
}

double SphereDynamics::free_frequency() const {
  return std::sqrt(cfg_.unit_mass * cfg_.gravity * cfg_.unit_com_offset / (C_ - B_ * B_ / A_));
}

double SphereDynamics::locked_frequency() const {
  return std::sqrt(cfg_.unit_mass * cfg_.gravity * cfg_.unit_com_offset / (A_ - 2 * B_ + C_));
}

double SphereDynamics::roll_frequency() const {
  return std::sqrt(cfg_.unit_mass * cfg_.gravity * cfg_.unit_com_offset / (A_ - 2 * B_ + Croll_));
}

double SphereDynamics::quasi_static_roll(double a) const {
  return quasi_static_theta(a);
}

double SphereDynamics::quasi_static_theta(double a) const {
  // Fixed point of sin(theta) = (A - B cos(theta)) a / (m g l R).
  const double k = a / (cfg_.unit_mass * cfg_.gravity * cfg_.unit_com_offset * cfg_.shell_radius);
  double th = 0;
  for (int i = 0; i < 50; ++i) th = std::asin(std::clamp((A_ - B_ * std::cos(th)) * k, -1.0, 1.0));
  return th;
}

double SphereDynamics::pendulum_slope_limit() const {
  return std::asin(std::clamp(cfg_.unit_mass * cfg_.unit_com_offset /
                                  ((cfg_.shell_mass + cfg_.unit_mass) * cfg_.shell_radius),
                              -1.0, 1.0));
}

double SphereDynamics::traction_slope_limit() const {
  if (cfg_.traction_mu <= 0 || cfg_.joint != JointMode::Motor)
    return std::numeric_limits<double>::infinity();
  // Steady climb: F = (M+m) g sin a must stay <= mu m g cos theta with sin theta = kappa sin a,
  // kappa = (M+m) R / (m l)  =>  sin^2 a <= mu^2 / (((M+m)/m)^2 + mu^2 kappa^2).
  const double m = cfg_.unit_mass, Mt = cfg_.shell_mass + m, mu = cfg_.traction_mu;
  const double kappa = Mt * cfg_.shell_radius / (m * cfg_.unit_com_offset);
  return std::asin(
      std::clamp(mu / std::sqrt((Mt / m) * (Mt / m) + mu * mu * kappa * kappa), 0.0, 1.0));
}

double SphereDynamics::max_slope() const {
  return std::min(pendulum_slope_limit(), traction_slope_limit());
}

}  // namespace peral::sim
