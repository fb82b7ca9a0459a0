#pragma once
// Four-wheel mecanum base (the paper's wheeled baseline) driven by the same (v, ω) commands as
// every platform: drive/wheels left/right are read in the common differential convention
// (command radius r_c, track d_c: v = r_c (u_L + u_R)/2, ω = r_c (u_R − u_L)/d_c), turned into
// the four mecanum wheel speeds (no strafing: w = (v ∓ ω (L_x + L_y)) / r_m per side), each
// through a first-order speed loop with saturation; the body follows the rollers' effective
// speed (roller slip: efficiency η < 1, plus slow random variation) through a traction-limited
// contact: the force along the heading is at most μ N cos 45° (45° rollers transmit force only
// normal to their axes), so slopes steeper than atan(μ / √2) cannot be climbed. Parameters and
// sources: components/sim/PLATFORMS.md.
#include <Eigen/Core>

#include "peral/sim/rng.hpp"

namespace peral::sim {

struct MecanumConfig {
  double command_radius{
      0.035};  ///< r_c [m] drive/wheels convention (= the controller's wheel_radius)
  double command_track{0.12};  ///< d_c [m] drive/wheels convention (= the controller's wheel_track)
  double wheel_radius{0.040};  ///< r_m [m] 80 mm mecanum wheels
  double half_wheelbase{0.085};  ///< L_x [m]
  double half_track{0.095};      ///< L_y [m]
  double mass{3.8};              ///< [kg] paper Table I
  double com_height{0.075};      ///< [m] COM above the floor
  double motor_lag{0.08};        ///< [s] wheel speed-loop time constant
  double max_wheel_speed{30.0};  ///< [rad/s] (≈ 290 rpm at the wheel)
  double deadband{
      2.0};  ///< [rad/s] |wheel set point| below this is not driven (motor start speed); 0 = none
  double roller_efficiency{0.95};  ///< η_v forward speed / r_m w (roller slip)
  double yaw_efficiency{0.85};  ///< η_ω yaw rate / kinematic yaw rate (rollers scrub when turning)
  double slip_variation{0.02};  ///< relative 1σ of the slow slip variation [-]
  double friction{0.30};        ///< μ roller-floor (hard plastic rollers)
  double contact_stiffness{
      0.03};  ///< [s] time constant of the body following the rollers (no slip limit)
  double tyre_stiffness{20000.0};  ///< [N/m] vertical, per wheel (body pitch from load transfer)
  double rolling_coeff{0.03};      ///< rolling resistance coefficient [-]
  double motor_kt{0.25};           ///< [N m/A] per wheel incl. gearbox
  double motor_resistance{2.5};    ///< [Ohm] per motor
};

class MecanumBase {
 public:
  explicit MecanumBase(MecanumConfig cfg = {}, Rng rng = Rng(1));
  void set_command(double left, double right);  ///< drive/wheels [rad/s], command convention
  void step(double dt, double slope);           ///< slope along the heading [rad], uphill > 0
  void block() { v_ = 0; }                      ///< hit an obstacle: stop translating

  double x{0}, y{0}, yaw{0}, distance{0};
  double speed() const { return v_; }      ///< [m/s] body, along the slope
  double yaw_rate() const { return w_; }   ///< [rad/s]
  double pitch() const { return pitch_; }  ///< [rad] body pitch from load transfer, > 0 nose up
  /// Wheel speeds the encoders measure, in the command convention (kinematic v, omega of the
  /// wheels, so roller slip makes wheel odometry and the body's motion diverge by eta).
  double wheel_left() const;
  double wheel_right() const;
  double motor_power() const { return power_; }
  double max_slope() const;  ///< [rad] atan(μ / √2)
  bool traction_limited() const { return limited_; }
  const MecanumConfig& config() const { return cfg_; }

 private:
  MecanumConfig cfg_;
  Rng rng_;
  double cmd_v_{0}, cmd_w_{0};
  double wl_{0}, wr_{0};  ///< [rad/s] side wheel speeds (front and rear of a side turn alike)
  double v_{0}, w_{0}, pitch_{0}, power_{0}, slip_{0};
  bool limited_{false};
};

}  // namespace peral::sim
