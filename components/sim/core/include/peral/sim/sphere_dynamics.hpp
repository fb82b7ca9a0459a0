#pragma once
// Pendulum-driven sphere: shell rolling without slip + internal drive unit (IDU) as a pendulum,
// driven by two wheel-speed loops. Derivation and sign conventions: components/sim/DYNAMICS.md.
//   phi   shell rolling angle (x = R_s*phi along the heading on flat ground)
//   theta IDU swing from the downward vertical, > 0 = COM swung forward (LiDAR nose up)
//   psi   roll of the whole sphere (unit and shell together: the two wheels lock relative roll)
//         about the heading axis, > 0 = COM to the left; in a left turn it leans in (psi > 0)
// The wheels roll on the inside of the shell: wheel speed u = R_s*(phi' + theta')/r, so at
// steady state v = R_s*phi' = r*(u_L + u_R)/2 and yaw rate = r*(u_R - u_L)/d (the controller's
// mapping). Real-robot effects (DYNAMICS.md "Drive as built"; parameters and sources in
// PLATFORMS.md): set points below the motors' start speed are not driven (deadband) and are clamped
// to the no-load speed; the board's speed loop runs at firmware_period on quantised encoder counts
// and holds its torque in between; the motors follow their speed-torque line; the wheels grip the
// shell through friction: creep slip grows with the traction force, and the torque is limited to mu
// N R.
#include <Eigen/Core>

#include "peral/sim/wheel_encoder.hpp"

namespace peral::sim {

enum class JointMode {
  Motor,
  Free,
  Locked
};  ///< Motor: speed loops; Free: tau = 0; Locked: ideal lock

// Defaults: the PERAL build of components/sim/PLATFORMS.md (platform_defaults() computes them
// from the part list; these are the same numbers rounded, for tests that build a SphereConfig{}).
struct SphereConfig {
  double shell_radius{0.125};         ///< R_s [m]
  double shell_mass{0.589};           ///< M [kg] 2.5 mm polycarbonate
  double shell_inertia{0.0};          ///< I_s [kg m^2]; <= 0: thin shell 2/3 M R^2
  double unit_mass{1.211};            ///< m [kg] 1.8 kg total - shell
  double unit_com_offset{0.0553};     ///< l [m] COM below the shell centre
  double unit_inertia{0.00366};       ///< I_p [kg m^2] about its COM, pitch axis
  double unit_roll_inertia{0.00425};  ///< [kg m^2] about its COM, roll (heading) axis
  double unit_yaw_inertia{0.00141};   ///< [kg m^2] about the vertical
  double wheel_radius{0.035};         ///< r [m]
  double wheel_track{0.12};           ///< d [m]
  double rolling_resistance{0.01};    ///< c_r [N m s/rad] on the shell rate
  double joint_damping{0.002};        ///< c_j [N m s/rad] on the shell-unit relative rate
  double roll_damping{0.004};         ///< [N m s/rad] on the roll swing
  double speed_loop_gain{0.25};       ///< K [N m per rad/s of wheel-speed error] shell torque
  double max_torque{
      1.2};  ///< [N m] shell torque saturation (both motors: the board's current limit)
  double motor_lag{0.05};        ///< [s] first-order lag of the commanded wheel speeds
  double max_wheel_speed{21.2};  ///< [rad/s] set-point clamp: no-load speed at the 11.1 V battery
  double deadband{
      1.47};  ///< [rad/s] |set point| below this is not driven (motor start speed); 0 = none
  double motor_stall_torque{
      1.36};  ///< [N m] per motor, wheel side, at 11.1 V (speed-torque line); 0 = none
  double firmware_period{
      0.01};  ///< [s] board speed-loop period (torque held in between); 0 = continuous, true speed
  double encoder_cpr{
      2248.86};             ///< [counts/wheel rev] quadrature counts the loop measures; 0 = exact
  double traction_mu{0.8};  ///< wheel-shell friction coefficient; 0 = rigid wheels (no slip)
  double slip_stiffness{
      10.0};  ///< [-] longitudinal slip stiffness / normal force (creep: s = F / (k N))
  double slip_min_speed{0.05};   ///< [m/s] creep is linear in the slip velocity below this speed
  double motor_kt{0.08};         ///< [N m/A] wheel-side torque constant (incl. gearbox)
  double motor_resistance{1.5};  ///< [Ohm] per motor
  double idle_power{0.0};        ///< [W] electronics
  double gravity{9.81};          ///< [m/s^2]
  JointMode joint{JointMode::Motor};
};

/// The same robot with an ideal drive: continuous speed loop on the true wheel speed, rigid
/// wheels, no deadband, no speed-torque line, exact encoders (for textbook checks and comparisons).
SphereConfig ideal_drive(SphereConfig c);

struct SphereState {
  double phi{0}, phi_dot{0};      ///< [rad], [rad/s]
  double theta{0}, theta_dot{0};  ///< [rad], [rad/s]
  double psi{0}, psi_dot{0};      ///< [rad], [rad/s]
  double yaw{0};                  ///< [rad]
  double x{0}, y{0};              ///< [m] shell centre, horizontal
  double u_left{0}, u_right{0};   ///< [rad/s] lagged wheel-speed set points
  double wheel_angle{0};          ///< [rad] mean drive-wheel angle (what the encoders count)
};

class SphereDynamics {
 public:
  explicit SphereDynamics(SphereConfig cfg = {});
  /// Advance by dt with RK4; `slope` [rad] is the ground incline along the heading (uphill > 0).
  void step(double dt, double slope);
  void set_command(double left, double right);  ///< wheel speeds [rad/s], saturated
  /// Stop the shell from rolling (hit an obstacle): phi_dot = 0, the unit keeps swinging.
  void block_rolling() { s_.phi_dot = 0; }

  SphereState& state() { return s_; }
  const SphereState& state() const { return s_; }
  const SphereConfig& config() const { return cfg_; }

  double yaw_rate() const;  ///< [rad/s]
  /// [rad/s] mean drive-wheel speed (R_s(phi'+theta') + slip velocity)/r, what the encoders turn
  /// with
  double wheel_speed_mean() const { return wheel_speed_; }
  double wheel_left() const {
    return wheel_speed_mean() - yaw_rate() * cfg_.wheel_track / (2 * cfg_.wheel_radius);
  }
  double wheel_right() const {
    return wheel_speed_mean() + yaw_rate() * cfg_.wheel_track / (2 * cfg_.wheel_radius);
  }
  double torque() const { return tau_; }         ///< [N m] shell torque of the last step
  double motor_power() const { return power_; }  ///< [W] electrical, both motors
  /// Total mechanical energy (pitch + roll) at slope `slope` [J] (potential zero at phi = 0).
  double energy(double slope) const;

  // Constants of the planar model (DYNAMICS.md): A = I_s + (M+m)R^2, B = m R l, C = I_p + m l^2.
  double A() const { return A_; }
  double B() const { return B_; }
  double C() const { return C_; }
  double free_frequency() const;    ///< [rad/s] sqrt(m g l / (C - B^2/A))
  double locked_frequency() const;  ///< [rad/s] sqrt(m g l / (A - 2B + C))
  double roll_frequency()
      const;  ///< [rad/s] sqrt(m g l / (A - 2B + C_roll)): the sphere rocking sideways
  /// Quasi-static roll in a steady turn with centripetal acceleration a = v w [m/s^2] (> 0 left):
  /// sin psi = (A - B cos psi) a / (m g l R), leaning into the turn.
  double quasi_static_roll(double lateral_accel) const;
  /// Quasi-static swing for a steady acceleration a [m/s^2] on flat ground: sin = (A - B cos)a/(m g
  /// l R).
  double quasi_static_theta(double accel) const;
  /// [rad] steepest steady climb: the pendulum limit asin(m l / ((M+m) R)) or, if lower, the
  /// traction limit (F = (M+m) g sin a <= mu m g cos theta at the swing the climb needs).
  double max_slope() const;
  double pendulum_slope_limit() const;  ///< [rad] asin(m l / ((M+m) R))
  double traction_slope_limit() const;  ///< [rad] +inf without the traction model
  /// Creep slip velocity [m/s] of the wheels on the shell for traction force F [N], normal force
  /// N [N] and shell surface speed v [m/s] (relative to the unit): F / (k N) * max(|v|, v_min).
  double slip_velocity(double force, double normal, double v) const;
  double normal_force(
      const SphereState& s) const;  ///< [N] wheels on the shell, m (g cos theta + l theta'^2)
  double commanded_torque() const { return tau_cmd_; }  ///< [N m] board speed-loop output (held)
  bool sliding() const { return sliding_; }             ///< traction limit reached in the last step

 private:
  struct Deriv {
    double dphi, ddphi, dtheta, ddtheta, dpsi, ddpsi, dyaw, dx, dy, dul, dur, dwheel, tau;
    bool sliding;
  };
  Deriv derivative(const SphereState& s, double slope) const;
  double shape_command(double u) const;  ///< deadband + clamp
  void firmware_tick();  ///< speed loop on the encoder counts, every firmware_period

  SphereConfig cfg_;
  SphereState s_;
  double cmd_left_{0}, cmd_right_{0};
  double A_, B_, C_, Croll_, Jroll_;
  double tau_{0}, power_{0}, prev_yaw_rate_{0}, wheel_speed_{0};
  double tau_cmd_{0}, fw_clock_{0};
  WheelEncoder enc_left_, enc_right_;
  bool sliding_{false};
};

}  // namespace peral::sim
