#pragma once
// Plain data of the LiDAR-inertial odometry: IMU samples, LiDAR points, the filter state.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace peral::odometry {

struct ImuSample {
  double t{0};                                    ///< [s]
  Eigen::Vector3d gyro{Eigen::Vector3d::Zero()};  ///< [rad/s] body frame
  Eigen::Vector3d acc{
      Eigen::Vector3d::Zero()};  ///< [m/s^2] specific force, body frame (incl. gravity)
};

struct LidarPoint {
  Eigen::Vector3f p;  ///< [m] LiDAR frame
  float t{0};         ///< [s] offset from the frame stamp
  float intensity{0};
};

/// A LiDAR frame: points sorted by t (lidar_ingest guarantees it; the core tolerates disorder).
struct LidarFrame {
  double stamp{0};  ///< [s] time of t = 0
  std::vector<LidarPoint> points;
};

/// Nominal state. Body = IMU frame; the LiDAR frame is `lidar_in_body` (rotation and
/// translation) in it.
struct NavState {
  double t{0};                                     ///< [s]
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};      ///< [m] body position in world
  Eigen::Matrix3d R{Eigen::Matrix3d::Identity()};  ///< body-to-world attitude
  Eigen::Vector3d v{Eigen::Vector3d::Zero()};      ///< [m/s] world velocity
  Eigen::Vector3d bg{Eigen::Vector3d::Zero()};     ///< [rad/s] gyro bias
  Eigen::Vector3d ba{Eigen::Vector3d::Zero()};     ///< [m/s^2] accel bias
  Eigen::Vector3d g{0, 0, -9.81};                  ///< [m/s^2] gravity in world
};

/// Error-state layout: [dp, dtheta (right perturbation), dv, dbg, dba, dg].
constexpr int kP = 0, kTh = 3, kV = 6, kBg = 9, kBa = 12, kG = 15, kDim = 18;
using Cov = Eigen::Matrix<double, kDim, kDim>;
using Vec18 = Eigen::Matrix<double, kDim, 1>;

}  // namespace peral::odometry
