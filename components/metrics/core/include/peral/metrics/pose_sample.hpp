#pragma once
// A timestamped pose, the unit every trajectory metric works on.
#include <Eigen/Geometry>
#include <vector>

namespace peral::metrics {

struct PoseSample {
  double t{0.0};                                         ///< [s] host (sim) time
  Eigen::Vector3d p{Eigen::Vector3d::Zero()};            ///< [m] position in world
  Eigen::Quaterniond q{Eigen::Quaterniond::Identity()};  ///< orientation in world
};
using Trajectory = std::vector<PoseSample>;  ///< sorted by t

/// Position of `traj` at time `t` by linear interpolation; false outside [front.t, back.t].
bool interpolate_position(const Trajectory& traj, double t, Eigen::Vector3d& out);

/// Length of the polyline through the positions [m].
double path_length(const Trajectory& traj);

}  // namespace peral::metrics
