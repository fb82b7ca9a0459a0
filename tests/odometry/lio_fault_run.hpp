#pragma once
// Closed-loop LIO runs on the analytic worlds with injected faults: IMU dropouts, sensor clock
// jumps and outlier stamps, an IMU placed with lever arm / rotation / time offset. Scores the
// estimate against the truth and records the health state of every frame.
#include <functional>
#include <vector>

#include "peral/odometry/lidar_inertial_odometry.hpp"
#include "synthetic_world.hpp"

namespace peral::odometry::test {

struct FaultPlan {
  std::function<bool(double)> drop_imu = [](double) {
    return false;
  };                                                                 ///< true time -> sample lost
  std::function<double(double)> clock = [](double t) { return t; };  ///< true time -> sensor stamp
  double outlier_at{-1};      ///< [s] true time of one IMU sample stamped `outlier_shift` off
  double outlier_shift{1.0};  ///< [s]
  Eigen::Isometry3d imu_in_lidar{Eigen::Isometry3d::Identity()};  ///< where the IMU really is
  double imu_clock_lag{0};   ///< [s] the IMU stamps its samples this late (true offset)
  double range_noise{0.01};  ///< [m]
  int points{4000};
};

struct FrameTrace {
  double t{0};  ///< [s] true time of the frame end
  Health health{Health::Initialising};
  FrameResult::Status status{FrameResult::Status::NotInitialised};
  double pos_err{0};  ///< [m] LiDAR position error
  double att_err_deg{0};
  double sigma_p{0};  ///< [m] sqrt of the largest position variance
  int weak{0};
};

struct FaultRun {
  std::vector<FrameTrace> frames;
  /// Largest position error among frames with a valid pose at true time >= t_from.
  double max_valid_err(double t_from = 0) const;
  double max_valid_att_deg(double t_from = 0) const;
  double final_err() const { return frames.empty() ? 1e9 : frames.back().pos_err; }
  bool saw(Health h) const;
  Health final_health() const {
    return frames.empty() ? Health::Initialising : frames.back().health;
  }
};

/// Feeds 200 Hz IMU and 10 Hz frames of `traj` in `world` for T seconds (arrival = true time).
FaultRun run_faults(LidarInertialOdometry& lio, const SyntheticWorld& world, const Trajectory& traj,
                    double T, const FaultPlan& plan, unsigned seed);

/// Config with the initial pose of `traj` and the extrinsic of `plan` (as a user would set it).
LioConfig config_for(const Trajectory& traj, const FaultPlan& plan = {});

}  // namespace peral::odometry::test
