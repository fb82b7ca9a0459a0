#pragma once
// Trotting quadruped base (the paper's rotating-LiDAR baseline) driven by the same (v, ω)
// commands: drive/wheels are read in the common differential convention and become body
// velocity commands, tracked with the gait controller's first-order lag and limits. The trot
// moves the body: height bob at twice the gait frequency (one bounce per diagonal stance),
// roll and pitch at the gait frequency, amplitudes scaled with speed (standing still: none).
// Parameters and sources: components/sim/PLATFORMS.md.
#include "peral/sim/rng.hpp"

namespace peral::sim {

struct QuadrupedConfig {
  double command_radius{0.035};   ///< r_c [m] drive/wheels convention
  double command_track{0.12};     ///< d_c [m]
  double mass{15.0};              ///< [kg] paper Table I
  double body_height{0.30};       ///< [m] trunk reference point above the floor, standing
  double velocity_lag{0.25};      ///< [s] body-velocity tracking time constant
  double max_speed{1.0};          ///< [m/s]
  double max_yaw_rate{1.5};       ///< [rad/s]
  double max_accel{1.0};          ///< [m/s^2] gait controller acceleration limit
  double gait_frequency{2.0};     ///< [Hz] trot cycle (one stance per diagonal pair)
  double bob_amplitude{0.005};    ///< [m] height bob at 2 f_g, at full gait
  double roll_amplitude{0.026};   ///< [rad] (1.5 deg) at f_g
  double pitch_amplitude{0.017};  ///< [rad] (1.0 deg) at f_g
  double gait_speed{0.3};         ///< [m/s] body motion amplitudes reach full scale at this speed
  double max_slope{0.52};  ///< [rad] 30 deg: legged robots of this class climb such stairs/ramps
  double cost_of_transport{
      1.0};  ///< [-] P = CoT m g v (legged robots: ~1; Seok et al. 2013, 0.5 for Cheetah)
  double standing_power{30.0};  ///< [W] holding posture
};

class QuadrupedBase {
 public:
  explicit QuadrupedBase(QuadrupedConfig cfg = {}, Rng rng = Rng(1));
  void set_command(double left, double right);
  void step(double dt, double slope);
  void block() { v_ = 0; }

  double x{0}, y{0}, yaw{0}, distance{0};
  double speed() const { return v_; }
  double yaw_rate() const { return w_; }
  double height_offset() const { return dz_; }  ///< [m] bob about body_height
  double pitch() const { return pitch_; }       ///< [rad] > 0 nose up
  double roll() const { return roll_; }         ///< [rad]
  double wheel_left() const { return (v_ - 0.5 * w_ * cfg_.command_track) / cfg_.command_radius; }
  double wheel_right() const { return (v_ + 0.5 * w_ * cfg_.command_track) / cfg_.command_radius; }
  double motor_power() const { return power_; }
  const QuadrupedConfig& config() const { return cfg_; }

 private:
  QuadrupedConfig cfg_;
  double cmd_v_{0}, cmd_w_{0}, v_{0}, w_{0}, phase_{0}, dz_{0}, pitch_{0}, roll_{0}, power_{0};
};

}  // namespace peral::sim
