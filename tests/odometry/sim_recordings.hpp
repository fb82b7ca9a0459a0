#pragma once
// Simulator recordings for the closed odometry tests and benchmarks (needs peral::sim_core).
// Scenarios drive the sphere open-loop: wheel speeds for a path, optionally with a bounded,
// non-periodic excitation added to the forward speed (what the controller's shaper does).
// A recording is an MCAP file of the topics the sim component publishes (imu, lidar/raw,
// sim/ground_truth: ros2msg schemas, CDR), so `peral play` feeds it to any host, Foxglove opens
// it, and `peral record` files of a robot load here too.
#include <functional>
#include <string>

#include "sim_run.hpp"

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
/// ms late), tactical_fig8 (30 s, the paper experiment's figure-8 in the tactical world).
Scenario scenario(const std::string& name);

/// Run the simulator; `sink` receives each 10 ms step (IMU, truth, frames) as produced; the
/// first chunk is the state at t = 0 (one truth sample). When `keep` is true the whole run is
/// also returned.
SimRun simulate(const Scenario& s, std::uint64_t seed, bool keep = true,
                const std::function<void(const SimRun& chunk)>& sink = {});

/// Simulate `s` into an MCAP recording at `path`: imu, lidar/raw and sim/ground_truth as the sim
/// component publishes them, each logged at the end of the 10 ms step that produced it (the
/// truth at t = 0 first). Throws std::runtime_error naming the file on I/O errors.
void record(const Scenario& s, std::uint64_t seed, const std::string& path);

/// A recording with imu, lidar/raw and sim/ground_truth (stamps in seconds of its clock).
/// Throws std::runtime_error naming the file when it is unreadable, truncated or lacks one.
SimRun load_recording(const std::string& path);

/// `<build>/odometry_recordings/<name>.mcap` (scenario `name`, seed 1), recorded first when
/// absent or not closed; parallel test processes wait for the one that records it.
std::string cached_recording_path(const std::string& name);
/// load_recording(cached_recording_path(name)).
SimRun cached_recording(const std::string& name);

}  // namespace peral::odometry::test
