#pragma once
// Differential-drive kinematics of the internal drive unit, with saturation and acceleration
// limits. u_L = (v - w d/2) / r, u_R = (v + w d/2) / r.
#include "peral/controller/types.hpp"

namespace peral::controller {

struct DiffDriveConfig {
  double wheel_radius{0.035};    ///< [m]
  double wheel_track{0.12};      ///< distance between the wheels d [m]
  double max_wheel_speed{20.0};  ///< [rad/s]
  double max_wheel_accel{60.0};  ///< [rad/s^2]
};

class DiffDrive {
 public:
  explicit DiffDrive(DiffDriveConfig cfg = {}) : cfg_(cfg) {}

  /// Exact inverse kinematics (no limits).
  WheelSpeeds to_wheels(const Twist2& t) const;
  /// Exact forward kinematics.
  Twist2 to_twist(const WheelSpeeds& w) const;
  /// Saturate `desired` (scaling both wheels, which keeps the curvature), then rate-limit it
  /// against `previous` over `dt`. Non-finite inputs count as zero; the result is always within
  /// +-max_wheel_speed and within max_wheel_accel*dt of a finite, in-limit `previous`.
  WheelSpeeds limit(const WheelSpeeds& desired, const WheelSpeeds& previous, double dt) const;

  const DiffDriveConfig& config() const { return cfg_; }

 private:
  DiffDriveConfig cfg_;
};

}  // namespace peral::controller
