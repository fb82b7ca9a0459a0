#pragma once
// Minimal SO(3) helpers (exponential and logarithm maps, skew matrix).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace peral::odometry {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

inline Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-10) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

inline Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  Eigen::AngleAxisd aa(R);
  double a = aa.angle();
  if (a > M_PI) a -= 2 * M_PI;
  return aa.axis() * a;
}

/// Rotation from roll, pitch, yaw (ZYX: R = Rz(yaw) Ry(pitch) Rx(roll)).
inline Eigen::Matrix3d rpy_to_rot(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline double yaw_of(const Eigen::Matrix3d& R) {
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace peral::odometry
