#pragma once
// Tightly coupled LiDAR-inertial odometry: an iterated error-state Kalman filter (FAST-LIO2
// family) over [p, R, v, bg, ba, g] with an iVox-style local map. Not thread-safe; feed
// IMU samples and frames in time order from one thread.
#include <deque>
#include <optional>
#include <vector>

#include "peral/odometry/imu_initializer.hpp"
#include "peral/odometry/imu_propagator.hpp"
#include "peral/odometry/point_to_plane.hpp"
#include "peral/odometry/voxel_downsample.hpp"
#include "peral/odometry/voxel_map.hpp"

namespace peral::odom {

struct LioConfig {
  ImuInitConfig init{};
  ImuNoise noise{};
  VoxelMapConfig map{};
  PointToPlaneConfig plane{};
  double downsample{0.4};            ///< [m] voxel size of the points used in the update (0 = all)
  int max_iterations{4};             ///< iterated-update iterations
  int plane_searches{2};             ///< most iterations that search neighbours (then planes are kept)
  double research_step{0.005};       ///< [m] re-search only if the pose moved more (rotation: x 10 m)
  double converged_step{1e-3};       ///< [m or rad] stop iterating below this update
  double point_noise{0.02};          ///< [m] std of one point-to-plane residual
  int min_points{50};                ///< fewer downsampled points: coast on IMU
  int min_inliers{30};               ///< fewer plane matches: coast on IMU, do not grow the map
  double max_coast{1.0};             ///< [s] without a LiDAR update before the output is degraded
  double imu_gap{0.05};              ///< [s] IMU interval counted as a gap
  Eigen::Vector3d lidar_in_body{Eigen::Vector3d::Zero()};       ///< [m] LiDAR origin in the IMU frame
  Eigen::Isometry3d initial_lidar_pose{Eigen::Isometry3d::Identity()};  ///< LiDAR pose in world at start
};

struct FrameResult {
  enum class Status { Ok, MapInitialised, NotInitialised, TimeBackwards, TooFewPoints, NoMatch };
  Status status{Status::NotInitialised};
  NavState state{};
  Cov P{Cov::Zero()};
  int points_in{0}, points_used{0}, inliers{0}, iterations{0};
  double ms_deskew{0}, ms_downsample{0}, ms_search{0}, ms_update{0}, ms_total{0};  ///< [ms] thread CPU time
  std::vector<Eigen::Vector3f> registered;  ///< deskewed frame in world (empty unless Ok / MapInitialised)
};

struct LioCounters {
  long imu{0}, imu_time_backwards{0}, imu_gaps{0}, imu_extrapolated{0}, init_restarts{0};
  long frames{0}, frames_ok{0}, frames_before_init{0}, frames_time_backwards{0}, frames_too_few{0},
      frames_no_match{0}, degraded_events{0}, recoveries{0};
};

const char* to_string(FrameResult::Status s);

class LidarInertialOdometry {
 public:
  explicit LidarInertialOdometry(LioConfig cfg = {});

  /// Returns the IMU-rate propagated state once initialised (nullopt before, or if rejected).
  std::optional<NavState> add_imu(const ImuSample& s);
  FrameResult add_frame(const LidarFrame& f);

  bool initialised() const { return initialised_; }
  /// No LiDAR update for more than max_coast (measured at the latest IMU sample).
  bool degraded() const;
  const NavState& state() const { return state_; }
  const Cov& covariance() const { return P_; }
  const VoxelMap& map() const { return map_; }
  const LioCounters& counters() const { return cnt_; }
  const LioConfig& config() const { return cfg_; }
  /// LiDAR pose in world for a body state.
  Eigen::Isometry3d lidar_pose(const NavState& x) const;

 private:
  void initialise(const ImuInitResult& r, const ImuSample& last);
  void propagate_to(double t_end, std::vector<TrajSample>* traj);
  int iterated_update(const std::vector<Eigen::Vector3f>& pts, FrameResult& res);
  void reset_fast();

  LioConfig cfg_;
  ImuInitializer init_;
  ImuPropagator prop_;
  VoxelMap map_;
  PointToPlane p2p_;
  VoxelDownsample down_;
  bool initialised_{false};
  bool was_degraded_{false};
  NavState state_;
  Cov P_{Cov::Identity()};
  std::deque<ImuSample> imu_buf_;  ///< samples newer than state_.t
  ImuSample last_meas_;            ///< newest sample at or before state_.t
  double last_imu_t_{-1e300};
  double last_update_t_{0};
  NavState fast_;
  ImuSample fast_last_;
  LioCounters cnt_;
  long frames_since_prune_{0};
  // per-frame scratch, kept to avoid reallocation
  std::vector<TrajSample> traj_;
  std::vector<Eigen::Vector3f> body_, sub_;
  std::vector<std::uint32_t> keep_;
  std::vector<PointToPlane::Plane> planes_;
};

}  // namespace peral::odom
