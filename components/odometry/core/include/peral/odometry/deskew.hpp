#pragma once
// Backward propagation: move every point of a frame to the body frame at the frame end,
// using the IMU trajectory integrated over the frame.
#include <vector>

#include "peral/odometry/imu_propagator.hpp"
#include "peral/odometry/types.hpp"

namespace peral::odometry {

/// `traj` sorted by t, `end` the state at the frame end. Points are LiDAR-frame, `lidar_in_body`
/// the LiDAR pose (axes and origin) in the body (IMU) frame. Writes body-frame (end-of-frame)
/// points to `out`. Points before traj.front().t or after `end.t` are extrapolated with the nearest
/// inputs.
void deskew(const LidarFrame& frame, const std::vector<TrajSample>& traj, const NavState& end,
            const Eigen::Isometry3d& lidar_in_body, std::vector<Eigen::Vector3f>& out);

}  // namespace peral::odometry
