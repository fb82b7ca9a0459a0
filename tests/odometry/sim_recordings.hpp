#pragma once
// Simulator recordings for the closed odometry tests and benchmarks (needs peral::sim_core).
// Scenarios drive the sphere open-loop: wheel speeds for a path, optionally with a bounded,
// non-periodic excitation added to the forward speed (what the controller's shaper does).
#include <functional>
#include <string>

#include "peral/odometry/recording.hpp"

namespace peral::odometry::test {

struct Scenario {
  std::string name;
  std::string world;    ///< "lab", "corridor"
  double duration{60};  ///< [s]
  bool excitation{true};
  std::string path;                             ///< "figure8" | "out_and_back"
  double speed{0.5};                            ///< [m/s]
  double radius{0.75};                          ///< [m] figure-8 circle radius
  double length{20};                            ///< [m] out_and_back leg length
  double start_x{0}, start_y{0}, start_yaw{0};  ///< [m, m, rad]
  int lidar_points_per_second{200000};
  // Where the simulated IMU chip sits on the LiDAR (sim ImuConfig placement).
  Eigen::Vector3d imu_lever_arm{Eigen::Vector3d::Zero()};  ///< [m]
  Eigen::Vector3d imu_rpy{Eigen::Vector3d::Zero()};        ///< [rad]
  double imu_time_offset{0};                               ///< [s] IMU stamp minus true time
};

/// Known scenarios: lab_fig8_exc_on, lab_fig8_exc_off (60 s), corridor_40m (out and back),
/// lab_fig8_imu_mounted (30 s, IMU at the MID360's lever arm, rotated 10 deg pitch / 90 deg yaw, 3
/// ms late).
Scenario scenario(const std::string& name);

/// Run the simulator; `sink` receives each chunk (IMU, truth, frames) as produced. When
/// `keep` is true the whole run is also returned.
Recording simulate(const Scenario& s, std::uint64_t seed, bool keep = true,
                   const std::function<void(const Recording& chunk)>& sink = {});

/// Load `<build>/odometry_recordings/<name>.rec`, generating and saving it first if absent.
Recording cached_recording(const std::string& name);

}  // namespace peral::odometry::test
