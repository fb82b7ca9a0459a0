#pragma once
// Analytic test world for the odometry tests: a box room with box obstacles, a smooth sensor
// trajectory, exact IMU from its derivatives and a MID360-like ray pattern.
#include <functional>
#include <random>
#include <vector>

#include "peral/odometry/types.hpp"

namespace peral::odometry::test {

struct Box {
  Eigen::Vector3d lo, hi;
};

struct Pose {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
};

class SyntheticWorld {
 public:
  /// Room interior [lo, hi]; obstacles are solid boxes inside it.
  SyntheticWorld();
  /// Featureless corridor 2 m wide, 160 m long, 2.5 m high: walls, floor, ceiling, nothing else.
  static SyntheticWorld corridor();
  /// Floor and ceiling only (walls beyond the LiDAR's range).
  static SyntheticWorld floor_ceiling();
  Box room{{-6, -4, 0}, {6, 4, 3}};
  std::vector<Box> obstacles;
  /// Range along the unit ray, or -1 when nothing is hit.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;
};

using Trajectory = std::function<Pose(double)>;

/// Exact IMU (body rate, specific force) of `traj` at t by central differences.
ImuSample imu_at(const Trajectory& traj, double t, const Eigen::Vector3d& g = {0, 0, -9.81});

struct FrameOptions {
  int points{4000};
  double period{0.1};       ///< [s]
  double range_noise{0.0};  ///< [m] std
  double min_range{0.1}, max_range{40};
};

/// One frame starting at t0: per point, the pose at its own time (so it is distorted by motion).
LidarFrame make_frame(const SyntheticWorld& w, const Trajectory& traj, double t0,
                      const FrameOptions& o, std::mt19937& rng);

/// Figure-8-like motion in the room with pitch/roll oscillation; stationary for `rest` seconds.
Trajectory wobbly_figure8(double rest = 1.0, double speed_scale = 1.0, double wobble = 1.0);

/// Straight run along +x from (x0, 0) at `speed` after `rest` seconds, with a small lateral
/// weave and the pitch/roll wobble of wobbly_figure8.
Trajectory straight_run(double x0, double speed, double rest = 1.0);

}  // namespace peral::odometry::test
