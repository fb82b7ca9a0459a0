#pragma once
// Replays a recording through the LIO core in time order and scores it against the truth.
#include <functional>

#include "peral/odometry/lidar_inertial_odometry.hpp"
#include "sim_run.hpp"

namespace peral::odometry::test {

struct ReplayScore {
  double ate_rmse{0};   ///< [m] pivot position RMSE over frames
  double ate_max{0};    ///< [m]
  double end_error{0};  ///< [m] pivot error at the last frame
  double distance{0};   ///< [m] travelled by the true pivot
  double att_rmse_deg{0};
  int frames{0}, frames_ok{0};
};

/// `on_frame` sees each result (e.g. for timing). pivot_in_lidar as the odom output uses.
// Default pivot: the sphere's shell centre, 0.047 m below its MID360 optical centre
// (components/sim/PLATFORMS.md).
ReplayScore replay(const SimRun& rec, LioConfig cfg,
                   const Eigen::Vector3d& pivot_in_lidar = {0, 0, -0.047},
                   const std::function<void(const FrameResult&)>& on_frame = {});

}  // namespace peral::odometry::test
