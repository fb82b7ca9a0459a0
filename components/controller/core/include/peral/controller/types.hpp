#pragma once
// Small planar types shared by the controller core.
#include <cmath>
#include <numbers>

namespace peral::controller {

struct Pose2 {
  double x{0.0};    ///< [m]
  double y{0.0};    ///< [m]
  double yaw{0.0};  ///< [rad]
};

struct Twist2 {
  double v{0.0};  ///< forward speed [m/s]
  double w{0.0};  ///< yaw rate [rad/s]
};

struct WheelSpeeds {
  double left{0.0};   ///< [rad/s]
  double right{0.0};  ///< [rad/s]
};

/// One sample of x*(t): same fields as peral::msg::ReferenceSample.
struct RefSample {
  double t{0.0};    ///< since trajectory start [s]
  double x{0.0};    ///< [m]
  double y{0.0};    ///< [m]
  double yaw{0.0};  ///< [rad]
  double v{0.0};    ///< [m/s]
  double w{0.0};    ///< [rad/s]
};

inline double wrap_angle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

inline bool all_finite(double a) {
  return std::isfinite(a);
}
template <class... T>
bool all_finite(double a, T... rest) {
  return std::isfinite(a) && all_finite(rest...);
}

/// Heading of the body x-axis projected on the floor. Odometry orientation is the LiDAR attitude,
/// which pitches and rolls with the drive unit; the projected x-axis is insensitive to that.
inline double yaw_from_quaternion(double qx, double qy, double qz, double qw) {
  const double r00 = 1.0 - 2.0 * (qy * qy + qz * qz);
  const double r10 = 2.0 * (qx * qy + qz * qw);
  return std::atan2(r10, r00);
}

inline double clampd(double v, double lo, double hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

}  // namespace peral::controller
