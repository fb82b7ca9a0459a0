// odometry: LiDAR-inertial odometry. imu + lidar/points -> odom (frame rate), odom/fast (IMU
// rate), cloud/registered (deskewed, world frame), diagnostics per frame.
#include <cmath>
#include <cstring>
#include <memory>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/odometry/frame_sync.hpp"
#include "peral/odometry/lidar_inertial_odometry.hpp"
#include "peral/odometry/so3.hpp"
#include "peral/pointcloud.hpp"

namespace peral::odometry {

class OdometryComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    declare(ctx);
    lio_ = std::make_unique<LidarInertialOdometry>(cfg_);
    sync_ = FrameSync(sync_cfg_);
    odom_pub_ = ctx.publish<nav_msgs::msg::Odometry>("odom", Qos::state());
    fast_pub_ = ctx.publish<nav_msgs::msg::Odometry>("odom/fast", Qos::sensor(20));
    cloud_pub_ = ctx.publish<sensor_msgs::msg::PointCloud2>("cloud/registered", Qos::sensor());
    ctx.subscribe<sensor_msgs::msg::Imu>(
        "imu", [this](const auto& m) { on_imu(*m); }, Qos::sensor(200));
    ctx.subscribe<sensor_msgs::msg::PointCloud2>(
        "lidar/points", [this](const auto& m) { on_points(*m); }, Qos::sensor());
    ctx.timer(0.02, [this] { on_timer(); });
  }

 private:
  void declare(Context& ctx) {
    auto& c = cfg_;
    ctx.param("initial_pose", initial_pose_,
              "LiDAR pose in world at start [x, y, z, roll, pitch, yaw]; roll/pitch are "
              "re-estimated from gravity",
              "m, rad", Range::closed(-1e4, 1e4));
    ctx.param("pivot_in_lidar", pivot_,
              "Published position point (shell centre) in the LiDAR frame [x, y, z]", "m",
              Range::closed(-10.0, 10.0));
    ctx.param("lidar_in_imu", lidar_in_imu_,
              "LiDAR origin in the IMU frame [x, y, z] (MID360 built-in IMU: [-0.011, -0.02329, "
              "0.04412], user manual v1.0 p. 12)",
              "m", Range::closed(-10.0, 10.0));
    ctx.param("lidar_rpy_in_imu", lidar_rpy_in_imu_,
              "LiDAR axes in the IMU frame [roll, pitch, yaw] (ZYX), p_imu = R p_lidar + t", "rad",
              Range::closed(-2 * M_PI, 2 * M_PI));
    ctx.param("imu_time_offset", c.imu_time_offset,
              "Added to IMU stamps to put them on the LiDAR clock", "s", Range::closed(-1.0, 1.0));
    ctx.param(
        "imu_outage", c.imu_stamps.outage,
        "IMU silence beyond which frames are tracked LiDAR-only and the filter re-initialises", "s",
        Range::positive(60.0));
    ctx.param("clock_jump", c.imu_stamps.jump,
              "Stamp step minus receive-clock step beyond which the IMU clock jumped", "s",
              Range::positive(3600.0));
    ctx.param("jump_confirm", c.imu_stamps.confirm,
              "IMU samples that must agree on a new timeline (fewer: outlier stamps, dropped)",
              "samples", Range::closed(2, 1000));
    ctx.param("degenerate_eigenvalue", c.degeneracy.min_eigenvalue,
              "Normalised registration information below which a pose direction is degenerate "
              "(projected out)",
              "ratio", Range::closed(0, 1.0));
    ctx.param("max_speed", c.max_speed, "Estimated speed above which the filter counts as diverged",
              "m/s", Range::positive(1e3));
    ctx.param("reinit_frames", c.reinit_frames, "Registered frames that end a re-initialisation",
              "frames", Range::closed(1, 1e6));
    ctx.param("child_frame_id", child_frame_, "child_frame_id of odom and odom/fast");
    ctx.param("init_duration", c.init.duration, "Stationary IMU interval averaged at start", "s",
              Range::positive(60.0));
    ctx.param("init_max_gyro_std", c.init.max_gyro_std,
              "Gyro std above which the start interval counts as moving", "rad/s",
              Range::positive(1e3));
    ctx.param("init_max_acc_std", c.init.max_acc_std,
              "Accel std above which the start interval counts as moving", "m/s^2",
              Range::positive(1e3));
    ctx.param("gravity", c.init.gravity, "Local gravity magnitude", "m/s^2",
              Range::closed(0.1, 100.0));
    ctx.param("gyro_noise", c.noise.gyro_noise, "Gyro white-noise density", "rad/s/sqrt(Hz)",
              Range::positive(1e3));
    ctx.param("acc_noise", c.noise.acc_noise, "Accel white-noise density", "m/s^2/sqrt(Hz)",
              Range::positive(1e3));
    ctx.param("gyro_bias_walk", c.noise.gyro_bias_walk, "Gyro bias random walk", "rad/s^2/sqrt(Hz)",
              Range::closed(0, 1e3));
    ctx.param("acc_bias_walk", c.noise.acc_bias_walk, "Accel bias random walk", "m/s^3/sqrt(Hz)",
              Range::closed(0, 1e3));
    ctx.param("map_resolution", c.map.resolution, "Voxel edge of the local map", "m",
              Range::closed(0.01, 100.0));
    ctx.param("map_points_per_voxel", c.map.max_points_per_voxel, "Points kept per map voxel",
              "points", Range::closed(1, 1000));
    ctx.param("map_min_point_dist", c.map.min_point_dist,
              "New map points closer than this to a kept one are skipped", "m",
              Range::closed(0, 100.0));
    ctx.param("map_radius", c.map.radius, "Map voxels farther than this from the robot are dropped",
              "m", Range::positive(1e4));
    ctx.param("map_neighbourhood", c.map.neighbourhood, "Voxels searched per query: 7, 19 or 27",
              "voxels");
    ctx.param("knn", c.plane.knn, "Neighbours per plane fit (<= 8)", "points",
              Range::closed(3, VoxelMap::kMaxK));
    ctx.param("max_nn_dist", c.plane.max_nn_dist, "Farthest neighbour accepted for a plane", "m",
              Range::positive(100.0));
    ctx.param("max_plane_dev", c.plane.max_plane_dev,
              "Plane rejected if a neighbour is farther from it", "m", Range::positive(100.0));
    ctx.param("max_plane_flatness", c.plane.max_flatness,
              "Plane rejected unless smallest/middle neighbour covariance eigenvalue is below this "
              "(line-like neighbourhoods)",
              "ratio", Range::closed(0, 1.0));
    ctx.param("residual_gate", c.plane.gate, "Residual accepted below gate*sqrt(range)",
              "m/sqrt(m)", Range::positive(100.0));
    ctx.param("max_residual", c.plane.max_residual,
              "Hard cap on an accepted point-to-plane residual", "m", Range::positive(100.0));
    ctx.param("downsample", c.downsample, "Voxel size of the points used in the update (0: all)",
              "m", Range::closed(0, 100.0));
    ctx.param("max_iterations", c.max_iterations, "Iterations of the iterated update", "iterations",
              Range::closed(1, 100));
    ctx.param("plane_searches", c.plane_searches,
              "Iterations that re-search map neighbours (later ones keep the planes)", "iterations",
              Range::closed(1, 100));
    ctx.param("research_step", c.research_step,
              "Re-search neighbours only if the iterate moved more than this since the last search "
              "(rotation counted at 10 m)",
              "m", Range::closed(0, 100.0));
    ctx.param("converged_step", c.converged_step, "Stop iterating when the update is smaller",
              "m, rad", Range::closed(0, 100.0));
    ctx.param("point_noise", c.point_noise, "Std of one point-to-plane residual", "m",
              Range::positive(100.0));
    ctx.param("min_points", c.min_points, "Fewer downsampled points: coast on the IMU", "points",
              Range::closed(0, 1e7));
    ctx.param("min_inliers", c.min_inliers, "Fewer plane matches: coast on the IMU", "points",
              Range::closed(0, 1e7));
    ctx.param("max_coast", c.max_coast,
              "Time without a LiDAR update before the pose is reported degraded", "s",
              Range::positive(3600.0));
    ctx.param("imu_gap", c.imu_stamps.gap, "IMU interval counted as a gap", "s",
              Range::positive(60.0));
    ctx.param("frame_wait", sync_cfg_.max_wait,
              "Longest wait for IMU to cover a frame before extrapolating", "s",
              Range::closed(0, 10.0));
    ctx.param("degraded_covariance", degraded_cov_,
              "Pose variance published while degraded (marks it invalid)", "m^2, rad^2",
              Range::positive());
    ctx.param("fast_decimation", fast_decimation_, "Publish odom/fast every n-th IMU sample",
              "samples", Range::closed(1, 1e6));
    ctx.param("publish_registered", publish_registered_, "Publish cloud/registered");
    if (initial_pose_.size() != 6)
      ctx.fail_param("initial_pose", "needs 6 numbers [x, y, z, roll, pitch, yaw]");
    if (pivot_.size() != 3) ctx.fail_param("pivot_in_lidar", "needs 3 numbers [x, y, z]");
    if (lidar_in_imu_.size() != 3) ctx.fail_param("lidar_in_imu", "needs 3 numbers [x, y, z]");
    if (lidar_rpy_in_imu_.size() != 3)
      ctx.fail_param("lidar_rpy_in_imu", "needs 3 numbers [roll, pitch, yaw]");
    if (!(c.imu_stamps.outage > c.imu_stamps.gap))
      ctx.fail_param("imu_outage", "must be > imu_gap");
    if (c.map.neighbourhood != 7 && c.map.neighbourhood != 19 && c.map.neighbourhood != 27)
      ctx.fail_param("map_neighbourhood",
                     "must be 7, 19 or 27, got " + std::to_string(c.map.neighbourhood));
    c.initial_lidar_pose = Eigen::Isometry3d::Identity();
    c.initial_lidar_pose.linear() =
        rpy_to_rot(initial_pose_[3], initial_pose_[4], initial_pose_[5]);
    c.initial_lidar_pose.translation() =
        Eigen::Vector3d(initial_pose_[0], initial_pose_[1], initial_pose_[2]);
    c.lidar_in_body = Eigen::Isometry3d::Identity();
    c.lidar_in_body.linear() =
        rpy_to_rot(lidar_rpy_in_imu_[0], lidar_rpy_in_imu_[1], lidar_rpy_in_imu_[2]);
    c.lidar_in_body.translation() =
        Eigen::Vector3d(lidar_in_imu_[0], lidar_in_imu_[1], lidar_in_imu_[2]);
    pivot_in_lidar_ = Eigen::Vector3d(pivot_[0], pivot_[1], pivot_[2]);
  }

  void on_imu(const sensor_msgs::msg::Imu& m) {
    const ImuSample s{from_msg(m.header().stamp()).sec(), to_eigen(m.angular_velocity()),
                      to_eigen(m.linear_acceleration())};
    const bool was_init = lio_->initialised();
    auto fast = lio_->add_imu(s, ctx_->now().sec());
    last_gyro_ = s.gyro;
    if (!was_init && lio_->initialised())
      ctx_->log().info("IMU initialised at t={:.3f} s, gyro bias [{:.4f} {:.4f} {:.4f}] rad/s", s.t,
                       lio_->state().bg.x(), lio_->state().bg.y(), lio_->state().bg.z());
    if (fast && ++imu_count_ % static_cast<unsigned>(fast_decimation_) == 0)
      fast_pub_.publish(make_odom(*fast, lio_->covariance(), s.gyro - fast->bg, lio_->degraded()));
    report_if_changed();
    process_ready(false);
  }

  void on_points(const sensor_msgs::msg::PointCloud2& m) {
    std::string why;
    auto v = CloudView::make(m, &why);
    if (!v) {
      ++rejected_malformed_;
      ctx_->log().warn("lidar/points rejected: {}", why);
      report_frame(nullptr, "malformed lidar/points: " + why);
      return;
    }
    LidarFrame f;
    f.stamp = from_msg(m.header().stamp()).sec();
    f.points = std::move(spare_points_);  // the last processed frame's buffer: no allocation
    f.points.resize(v->size());
    if (const PointXYZIT* packed = v->packed()) {
      for (std::size_t i = 0; i < v->size(); ++i) {
        const PointXYZIT& q = packed[i];
        f.points[i] = {Eigen::Vector3f(q.x, q.y, q.z), q.t, q.intensity};
      }
    } else {
      for (std::size_t i = 0; i < v->size(); ++i) {
        const PointXYZIT q = v->point(i);
        f.points[i] = {Eigen::Vector3f(q.x, q.y, q.z), q.t, q.intensity};
      }
    }
    sync_.push(std::move(f), ctx_->now().ns);
    process_ready(false);
  }

  void on_timer() {
    process_ready(true);
    lio_->tick(ctx_->now().sec());  // notices an IMU outage while nothing arrives
    report_if_changed();
  }

  /// Health transitions are logged and reported when they happen, not only with the next frame.
  void report_if_changed() {
    const Health h = lio_->health();
    if (h == reported_health_) return;
    if (pose_valid(h) || h == Health::Initialising)
      ctx_->log().info("health {} -> {}{}", to_string(reported_health_), to_string(h),
                       lio_->reason().empty() ? "" : ": " + lio_->reason());
    else
      ctx_->log().warn("health {} -> {}: {}", to_string(reported_health_), to_string(h),
                       lio_->reason());
    reported_health_ = h;
    report_frame(nullptr);
  }

  /// Process frames whose end the IMU has reached; with `timeout`, also frames waited on too long.
  void process_ready(bool timeout) {
    while (auto p = sync_.pop(lio_->last_imu_time(), ctx_->now().ns, timeout)) {
      FrameResult r = lio_->add_frame(p->frame, Time{p->arrived_ns}.sec());
      publish(r, p->frame);
      lio_->recycle(std::move(r.registered));
      spare_points_ = std::move(p->frame.points);
    }
  }

  void publish(const FrameResult& r, const LidarFrame& f) {
    using S = FrameResult::Status;
    if (r.status == S::NotInitialised) warn_if_never_still();
    if (r.status != S::NotInitialised && r.status != S::TimeBackwards &&
        r.status != S::ClockMismatch) {
      odom_pub_.publish(make_odom(r.state, r.P, last_gyro_ - r.state.bg, lio_->degraded()));
    }
    if (publish_registered_ && !r.registered.empty()) {
      // make_cloud's layout, written straight into the message (no intermediate point vector).
      // Same order as the input frame: keep intensity; t = 0 (points are at the frame end now).
      const auto st = to_msg(Time::from_sec(r.state.t));
      sensor_msgs::msg::PointCloud2 cloud = make_cloud({}, "world", st.sec(), st.nanosec());
      const std::size_t n = r.registered.size();
      cloud.width(static_cast<std::uint32_t>(n));
      cloud.row_step(static_cast<std::uint32_t>(n * sizeof(PointXYZIT)));
      std::vector<std::uint8_t> data(n * sizeof(PointXYZIT));
      for (std::size_t i = 0; i < n; ++i) {
        const PointXYZIT q{r.registered[i].x(), r.registered[i].y(), r.registered[i].z(),
                           f.points[i].intensity, 0.f};
        std::memcpy(data.data() + i * sizeof(PointXYZIT), &q, sizeof q);
      }
      cloud.data(std::move(data));
      cloud_pub_.publish(std::move(cloud));
    }
    report_frame(&r);
  }

  /// Frames keep coming but the IMU was never still: say so once (a recording started while
  /// the robot moved, or a robot started rolling), not only in diagnostics.
  void warn_if_never_still() {
    ++uninitialised_frames_;
    if (!first_uninitialised_.ns) first_uninitialised_ = ctx_->now();
    if (warned_never_still_ || (ctx_->now() - first_uninitialised_).sec() < kNeverStillWarn) return;
    warned_never_still_ = true;
    ctx_->log().warn(
        "{} frames dropped in {:.1f} s: no stationary IMU interval yet (the odometry initialises "
        "at rest at initial_pose)",
        uninitialised_frames_, (ctx_->now() - first_uninitialised_).sec());
  }

  void report_frame(const FrameResult* r, const std::string& problem = "") {
    const auto& k = lio_->counters();
    std::vector<std::pair<std::string, double>> c{
        {"frames", double(k.frames)},
        {"frames_ok", double(k.frames_ok)},
        {"frames_before_init", double(k.frames_before_init)},
        {"frames_time_backwards", double(k.frames_time_backwards)},
        {"frames_too_few_points", double(k.frames_too_few)},
        {"frames_no_match", double(k.frames_no_match)},
        {"frames_malformed", double(rejected_malformed_)},
        {"frames_dropped_queue", double(sync_.dropped())},
        {"imu", double(k.imu)},
        {"imu_time_backwards", double(k.imu_time_backwards)},
        {"imu_gaps", double(k.imu_gaps)},
        {"imu_extrapolated", double(k.imu_extrapolated)},
        {"degraded_events", double(k.degraded_events)},
        {"recoveries", double(k.recoveries)},
        {"imu_outliers", double(k.imu_outliers)},
        {"imu_outages", double(k.imu_outages)},
        {"clock_jumps", double(k.clock_jumps)},
        {"imu_invalid", double(k.imu_invalid)},
        {"frames_clock_mismatch", double(k.frames_clock_mismatch)},
        {"frames_lidar_only", double(k.frames_lidar_only)},
        {"frames_degenerate", double(k.frames_degenerate)},
        {"reinits", double(k.reinits)},
        {"divergences", double(k.divergences)},
        {"health", double(static_cast<int>(lio_->health()))},
        {"imu_rate", lio_->imu_rate()},
        {"map_voxels", double(lio_->map().num_voxels())},
        {"map_points", double(lio_->map().num_points())},
        {"points_refused", double(k.points_refused)},
        {"map_bytes", double(lio_->map().memory_bytes())}};
    std::string text = "ok";
    DiagLevel level = DiagLevel::Ok;
    if (r) {
      c.insert(c.end(), {{"iterations", double(r->iterations)},
                         {"inliers", double(r->inliers)},
                         {"points_in", double(r->points_in)},
                         {"points_used", double(r->points_used)},
                         {"ms_total", r->ms_total},
                         {"ms_deskew", r->ms_deskew},
                         {"ms_downsample", r->ms_downsample},
                         {"ms_search", r->ms_search},
                         {"ms_update", r->ms_update},
                         {"weak_directions", double(r->weak_directions)},
                         {"info_eig_min", r->info_eigenvalues(0)}});
      text = to_string(r->status);
      if (r->status != FrameResult::Status::Ok && r->status != FrameResult::Status::MapInitialised)
        level = DiagLevel::Warn;
    }
    if (!problem.empty())
      text = problem,
      level = problem.rfind("degraded", 0) == 0 ? DiagLevel::Error : DiagLevel::Warn;
    // Health wins over the frame status: Degenerate is a WARN (pose usable, covariance inflated
    // along the weak directions), every state without a valid pose an ERROR ("degraded ...").
    const Health h = lio_->health();
    if (!lio_->initialised())
      text = "waiting for a stationary IMU interval", level = DiagLevel::Warn;
    else if (h == Health::Degenerate)
      text = "degraded (degenerate): " + lio_->reason(), level = DiagLevel::Warn;
    else if (!pose_valid(h))
      text = std::string("degraded (") + to_string(h) + "): " + lio_->reason() + "; pose not valid",
      level = DiagLevel::Error;
    ctx_->report(level, text, c);
  }

  nav_msgs::msg::Odometry make_odom(const NavState& x, const Cov& P, const Eigen::Vector3d& omega,
                                    bool degraded) const {
    nav_msgs::msg::Odometry o;
    o.header(make_header(Time::from_sec(x.t), "world"));
    o.child_frame_id(child_frame_);
    // Published point: pivot = LiDAR pose applied to pivot_in_lidar; attitude = LiDAR attitude.
    const Eigen::Matrix3d& R_bl = cfg_.lidar_in_body.linear();
    const Eigen::Vector3d k = cfg_.lidar_in_body * pivot_in_lidar_;  // pivot in the IMU frame
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = x.R * R_bl;
    T.translation() = x.p + x.R * k;
    o.pose().pose(to_msg(T));
    // Covariance through J = [[I, -R[k]x], [0, R]] (right-perturbed attitude -> world axes).
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    J.topLeftCorner<3, 3>().setIdentity();
    J.topRightCorner<3, 3>() = -x.R * skew(k);
    J.bottomRightCorner<3, 3>() = x.R;
    Eigen::Matrix<double, 6, 6> S = J * P.topLeftCorner<6, 6>() * J.transpose();
    if (degraded) S = Eigen::Matrix<double, 6, 6>::Identity() * degraded_cov_;
    for (int i = 0; i < 36; ++i)
      o.pose().covariance()[static_cast<std::size_t>(i)] = S(i / 6, i % 6);
    // Twist of the pivot in the child (LiDAR-attitude) frame; omega is the IMU-frame rate.
    const Eigen::Vector3d v_body = R_bl.transpose() * (x.R.transpose() * x.v + omega.cross(k));
    o.twist().twist().linear(to_msg_vec(v_body));
    o.twist().twist().angular(to_msg_vec(R_bl.transpose() * omega));
    const Eigen::Matrix3d Rl = x.R * R_bl;
    const Eigen::Matrix3d Pv = Rl.transpose() * P.block<3, 3>(kV, kV) * Rl;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        o.twist().covariance()[static_cast<std::size_t>(i * 6 + j)] =
            degraded ? degraded_cov_ * (i == j) : Pv(i, j);
    const double gn = lio_->gyro_sample_variance();
    for (int i = 3; i < 6; ++i) o.twist().covariance()[static_cast<std::size_t>(i * 6 + i)] = gn;
    return o;
  }

  Context* ctx_{nullptr};
  LioConfig cfg_;
  std::unique_ptr<LidarInertialOdometry> lio_;
  std::vector<double> initial_pose_{0, 0, 0, 0, 0, 0}, pivot_{0, 0, -0.047}, lidar_in_imu_{0, 0, 0},
      lidar_rpy_in_imu_{0, 0, 0};
  Eigen::Vector3d pivot_in_lidar_{0, 0, -0.047};
  FrameSyncConfig sync_cfg_;
  FrameSync sync_;
  double degraded_cov_{1e6};
  int fast_decimation_{1};
  bool publish_registered_{true};
  std::string child_frame_{"base"};
  Eigen::Vector3d last_gyro_{Eigen::Vector3d::Zero()};
  std::vector<LidarPoint> spare_points_;  ///< buffer of the last processed frame, reused
  unsigned imu_count_{0};
  long rejected_malformed_{0}, uninitialised_frames_{0};
  static constexpr double kNeverStillWarn = 2.0;  ///< [s] of frames without initialisation
  Time first_uninitialised_{};
  bool warned_never_still_{false};
  Health reported_health_{Health::Initialising};
  Publisher<nav_msgs::msg::Odometry> odom_pub_, fast_pub_;
  Publisher<sensor_msgs::msg::PointCloud2> cloud_pub_;
};

}  // namespace peral::odometry

PERAL_REGISTER_COMPONENT(peral::odometry::OdometryComponent, "odometry",
                         "LiDAR-inertial odometry (iterated error-state Kalman filter, iVox map): "
                         "odom, odom/fast, cloud/registered")
