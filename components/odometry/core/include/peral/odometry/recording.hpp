#pragma once
// A recorded run (IMU, LiDAR frames, ground truth) in a small binary file, so odometry tests
// and benchmarks replay simulator output without running the simulator.
//
// Layout (little-endian): "PERALREC", u32 version, str name, pose initial_lidar,
// u64 n_imu x {f64 t, gyro[3], acc[3]}, u64 n_truth x {f64 t, pose lidar, f64 pivot[3]},
// u64 n_frames x {f64 stamp, u32 n, n x {f32 x, y, z, intensity, t}}; pose = f64 x,y,z,qw,qx,qy,qz.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "peral/odometry/types.hpp"

namespace peral::odometry {

struct TruthSample {
  double t{0};
  Eigen::Isometry3d lidar{Eigen::Isometry3d::Identity()};  ///< LiDAR pose in world
  Eigen::Vector3d pivot{Eigen::Vector3d::Zero()};          ///< [m] shell centre in world
};

struct Recording {
  std::string name;
  Eigen::Isometry3d initial_lidar{Eigen::Isometry3d::Identity()};
  std::vector<ImuSample> imu;
  std::vector<TruthSample> truth;
  std::vector<LidarFrame> frames;

  /// Throws std::runtime_error naming the file on I/O or format errors.
  void save(const std::string& path) const;
  static Recording load(const std::string& path);
  /// Truth interpolated at t (linear position, slerp attitude), clamped to the recorded span.
  TruthSample truth_at(double t) const;
};

}  // namespace peral::odometry
