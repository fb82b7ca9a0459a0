#pragma once
// Tightly coupled LiDAR-inertial odometry: an iterated error-state Kalman filter (FAST-LIO2
// family) over [p, R, v, bg, ba, g] with an iVox-style local map. Not thread-safe; feed
// IMU samples and frames in time order from one thread.
//
// It knows when it is lost (health.hpp): degenerate geometry (projected update, the IMU carries
// the weak directions), IMU outages (LiDAR-only tracking, map frozen, re-initialisation when
// the IMU returns), clock jumps and outlier stamps (StampMonitor against the receive clock),
// divergence (reset to the last good pose). Every transition is counted and has a reason.
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "peral/odometry/degeneracy.hpp"
#include "peral/odometry/health.hpp"
#include "peral/odometry/imu_initializer.hpp"
#include "peral/odometry/imu_propagator.hpp"
#include "peral/odometry/point_to_plane.hpp"
#include "peral/odometry/stamp_monitor.hpp"
#include "peral/odometry/voxel_downsample.hpp"
#include "peral/odometry/voxel_map.hpp"

namespace peral::odometry {

struct LioConfig {
  ImuInitConfig init{};
  ImuNoise noise{};
  VoxelMapConfig map{};
  PointToPlaneConfig plane{};
  DegeneracyConfig degeneracy{};
  double degenerate_acc_std{
      0.02};  ///< [m/s^2/sqrt(Hz)] unmodelled acceleration error along a weak translation
  double degenerate_rate_std{
      1e-3};  ///< [rad/s/sqrt(Hz)] unmodelled rate error about a weak rotation
  StampMonitorConfig imu_stamps{};  ///< gap / outage / jump bounds of the IMU stream
  double nominal_imu_rate{200.0};   ///< [Hz] until measured (MID360 IMU: 200 Hz, datasheet)
  double downsample{0.4};           ///< [m] voxel size of the points used in the update (0 = all)
  int max_iterations{4};            ///< iterated-update iterations
  int plane_searches{2};        ///< most iterations that search neighbours (then planes are kept)
  double research_step{0.005};  ///< [m] re-search only if the pose moved more (rotation: x 10 m)
  double converged_step{1e-3};  ///< [m or rad] stop iterating below this update
  double point_noise{0.02};     ///< [m] std of one point-to-plane residual
  int min_points{50};           ///< fewer downsampled points: coast on IMU
  int min_inliers{30};          ///< fewer plane matches: coast on IMU, do not grow the map
  double max_coast{1.0};        ///< [s] without a LiDAR update before the output is degraded
  // Recovery (what the platform can do bounds what a frame without IMU may have moved).
  double max_speed{3.0};             ///< [m/s] faster estimates are divergence (sphere: <= 1 m/s)
  double outage_acc_std{2.0};        ///< [m/s^2] unknown acceleration while the IMU is out
  double outage_rate_std{2.0};       ///< [rad/s] unknown change of body rate while the IMU is out
  double reinit_velocity_std{0.5};   ///< [m/s] velocity prior after an outage / jump / divergence
  double reinit_attitude_std{0.03};  ///< [rad] attitude prior added on re-initialisation
  double reinit_position_std{0.05};  ///< [m] position prior added on re-initialisation
  int reinit_frames{10};             ///< consecutive registered frames that end re-initialisation
  double frame_clock_tolerance{
      0.5};  ///< [s] frame stamp vs IMU clock (both against arrival) mismatch
  /// LiDAR pose in the IMU (body) frame: axes R_bl and origin t_bl, p_imu = R_bl p_lidar + t_bl.
  Eigen::Isometry3d lidar_in_body{Eigen::Isometry3d::Identity()};
  double imu_time_offset{0};  ///< [s] added to IMU stamps: t_lidar_clock = t_imu + offset
  Eigen::Isometry3d initial_lidar_pose{
      Eigen::Isometry3d::Identity()};  ///< LiDAR pose in world at start
};

struct FrameResult {
  enum class Status {
    Ok,
    MapInitialised,
    NotInitialised,
    TimeBackwards,
    TooFewPoints,
    NoMatch,
    ClockMismatch
  };
  Status status{Status::NotInitialised};
  Health health{Health::Initialising};
  NavState state{};
  Cov P{Cov::Zero()};
  int points_in{0}, points_used{0}, inliers{0}, iterations{0};
  int weak_directions{0};               ///< degenerate directions projected out of the update
  Vec6 info_eigenvalues{Vec6::Zero()};  ///< normalised information eigenvalues (ascending)
  double ms_deskew{0}, ms_downsample{0}, ms_search{0}, ms_update{0},
      ms_total{0};  ///< [ms] thread CPU time
  std::vector<Eigen::Vector3f>
      registered;  ///< deskewed frame in world (empty unless Ok / MapInitialised)
};

struct LioCounters {
  long imu{0}, imu_time_backwards{0}, imu_gaps{0}, imu_extrapolated{0}, init_restarts{0};
  long imu_outliers{0}, imu_outages{0}, clock_jumps{0}, imu_invalid{0};
  long frames{0}, frames_ok{0}, frames_before_init{0}, frames_time_backwards{0}, frames_too_few{0},
      frames_no_match{0}, frames_clock_mismatch{0}, frames_lidar_only{0}, frames_degenerate{0};
  long degraded_events{0}, recoveries{0}, reinits{0}, divergences{0};
  /// Points dropped for having no voxel (not finite, or beyond VoxelMap::kKeyRange voxels):
  /// by the downsampling, and by the map (a registered point out of its reach).
  long points_refused{0};
};

const char* to_string(FrameResult::Status s);

class LidarInertialOdometry {
 public:
  explicit LidarInertialOdometry(LioConfig cfg = {});

  /// IMU sample (its own clock; imu_time_offset is added here). `arrival` [s] is when it was
  /// received on a monotonic local clock (NaN: unknown; clock jumps then cannot be told from
  /// outages). Returns the IMU-rate propagated state once initialised (nullopt before, or if held).
  std::optional<NavState> add_imu(const ImuSample& s, double arrival = NAN);
  FrameResult add_frame(const LidarFrame& f, double arrival = NAN);
  /// Hands a FrameResult::registered buffer back, so the next frame fills it instead of
  /// allocating (optional).
  void recycle(std::vector<Eigen::Vector3f>&& registered) {
    spare_registered_ = std::move(registered);
  }
  /// Receive-clock time `now` [s] without data: notices an IMU outage while nothing arrives.
  void tick(double now);

  bool initialised() const { return initialised_; }
  Health health() const;
  /// Why the current health state, with numbers (empty when Ok).
  std::string reason() const;
  /// The pose is not usable (any state but Ok and Degenerate).
  bool degraded() const { return !pose_valid(health()) && initialised_; }
  const NavState& state() const { return state_; }
  const Cov& covariance() const { return P_; }
  const VoxelMap& map() const { return map_; }
  const LioCounters& counters() const { return cnt_; }
  const LioConfig& config() const { return cfg_; }
  /// Newest accepted IMU stamp (LiDAR clock); frames ending before it can be processed.
  double last_imu_time() const { return imu_clock_.started() ? imu_clock_.last() : -1e300; }
  /// [Hz] measured IMU rate (0 before two samples).
  double imu_rate() const { return imu_clock_.period() > 0 ? 1.0 / imu_clock_.period() : 0.0; }
  /// [(rad/s)^2] variance of one gyro sample: white-noise density^2 x the (measured, else
  /// nominal) IMU rate.
  double gyro_sample_variance() const {
    const double rate = imu_rate() > 0 ? imu_rate() : cfg_.nominal_imu_rate;
    return cfg_.noise.gyro_noise * cfg_.noise.gyro_noise * rate;
  }
  /// LiDAR pose in world for a body state.
  Eigen::Isometry3d lidar_pose(const NavState& x) const;

 private:
  void initialise(const ImuInitResult& r, const ImuSample& last);
  void propagate_to(double t_end, std::vector<TrajSample>* traj);
  void propagate_lidar_only(double t_end, std::vector<TrajSample>* traj);
  int iterated_update(const std::vector<Eigen::Vector3f>& pts, FrameResult& res);
  void reset_fast();
  void set_health(Health h, std::string why);
  void start_reinit(const std::string& why);
  bool diverged(const NavState& x, const Cov& P) const;

  LioConfig cfg_;
  ImuInitializer init_;
  ImuPropagator prop_;
  VoxelMap map_;
  PointToPlane p2p_;
  VoxelDownsample down_;
  Degeneracy degeneracy_;
  StampMonitor imu_clock_;
  bool initialised_{false};
  bool was_degraded_{false};
  Health health_{Health::Initialising};
  std::string reason_;
  int reinit_left_{0};
  NavState state_;
  Cov P_{Cov::Identity()};
  std::deque<ImuSample> imu_buf_;  ///< samples newer than state_.t
  ImuSample last_meas_;            ///< newest sample at or before state_.t
  double last_update_t_{0};
  NavState good_;       ///< state after the last registered frame (divergence fallback)
  NavState prev_good_;  ///< the one before (body rate while the IMU is out)
  bool has_good_{false}, has_prev_good_{false};
  NavState fast_;
  ImuSample fast_last_;
  LioCounters cnt_;
  long frames_since_prune_{0};
  std::string degenerate_why_;
  // per-frame scratch, kept to avoid reallocation
  std::vector<TrajSample> traj_;
  std::vector<Eigen::Vector3f> body_, sub_;
  std::vector<Eigen::Vector3f> spare_registered_;  ///< recycle()d buffer for the next frame
  std::vector<std::uint32_t> keep_;
  std::vector<PointToPlane::Plane> planes_;
};

}  // namespace peral::odometry
