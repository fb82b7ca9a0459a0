#pragma once
// A simulated run in memory (IMU, LiDAR frames, ground truth), as the odometry tests replay it
// through the LIO core. On disk it is an MCAP recording (sim_recordings.hpp), the format
// `peral record` writes and `peral play` plays.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "peral/odometry/types.hpp"

namespace peral::odometry::test {

struct TruthSample {
  double t{0};                                             ///< [s]
  Eigen::Isometry3d lidar{Eigen::Isometry3d::Identity()};  ///< LiDAR pose in world
  Eigen::Isometry3d robot{Eigen::Isometry3d::Identity()};  ///< shell centre (pivot), yaw frame
  Eigen::Vector3d pivot() const { return robot.translation(); }  ///< [m] in world
};

struct SimRun {
  std::string name;
  Eigen::Isometry3d initial_lidar{Eigen::Isometry3d::Identity()};  ///< LiDAR pose at t = 0
  std::vector<ImuSample> imu;
  std::vector<TruthSample> truth;
  std::vector<LidarFrame> frames;

  /// Truth interpolated at t (linear position, slerp attitude), clamped to the recorded span.
  TruthSample truth_at(double t) const;
};

}  // namespace peral::odometry::test
