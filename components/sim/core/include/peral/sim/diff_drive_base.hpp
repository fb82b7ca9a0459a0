#pragma once
// Kinematic differential/mecanum base for the baseline platforms: wheel-speed set points with
// a first-order lag and saturation, v = r(u_L+u_R)/2, yaw rate = r(u_R-u_L)/d, rigid chassis.
#include <Eigen/Core>

namespace peral::sim {

struct DiffDriveConfig {
  double wheel_radius{0.035};    ///< r [m] (same mapping as the sphere, so one controller drives both)
  double wheel_track{0.12};      ///< d [m]
  double motor_lag{0.05};        ///< [s]
  double max_wheel_speed{40.0};  ///< [rad/s]
  double mass{3.0};              ///< [kg] for the motor-power model
  double rolling_coeff{0.02};    ///< rolling resistance coefficient [-]
  double motor_kt{0.08};         ///< [N m/A]
  double motor_resistance{1.5};  ///< [Ohm]
};

class DiffDriveBase {
 public:
  explicit DiffDriveBase(DiffDriveConfig cfg = {});
  void set_command(double left, double right);
  void step(double dt, double slope);
  void block() {  ///< hit an obstacle: keep turning, stop translating
    const double h = 0.5 * (u_right_ - u_left_);
    u_left_ = -h;
    u_right_ = h;
  }

  double x{0}, y{0}, yaw{0}, distance{0};
  double speed() const { return 0.5 * cfg_.wheel_radius * (u_left_ + u_right_); }          ///< [m/s]
  double yaw_rate() const { return cfg_.wheel_radius / cfg_.wheel_track * (u_right_ - u_left_); }  ///< [rad/s]
  double wheel_left() const { return u_left_; }
  double wheel_right() const { return u_right_; }
  double motor_power() const { return power_; }
  const DiffDriveConfig& config() const { return cfg_; }

 private:
  DiffDriveConfig cfg_;
  double cmd_left_{0}, cmd_right_{0}, u_left_{0}, u_right_{0}, power_{0};
};

}  // namespace peral::sim
