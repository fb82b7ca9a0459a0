// sim component: the simulated robot (platform dynamics + MID360 + IMU) on the host clock.
// Consumes drive/wheels; publishes lidar/raw, imu, drive/feedback (what the robot's sensors and
// drive board deliver, each after its latency) and sim/ground_truth, sim/odom (metrics only,
// undelayed). Thin glue over
// peral::sim::Simulator (components/sim/core). Stamps are start time + sim time; under the
// lockstep clock the start is 0, so on `rotating` the mount angle is rotate_rate * stamp (what
// lidar_ingest's encoder model mount_rate * (stamp + t_i) assumes).
#include <cstring>
#include <deque>
#include <memory>
#include <optional>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"
#include "peral/sim/platform_specs.hpp"
#include "peral/sim/simulator.hpp"

namespace peral::sim {
namespace {

struct SimComponentConfig {
  std::string world{"lab"};
  std::string platform{"sphere"};
  std::vector<double> start;  ///< [x, y, yaw_deg]; empty: the world's start
  std::string lidar_frame{"lidar"};
  bool lidar_enabled{true};
  std::vector<double> lidar_offset;  ///< empty: the platform's (PLATFORMS.md)
  std::vector<double> rotate_axis{1.0, 0.0, 0.0};
};

class SimComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    auto& sc = sim_cfg_;
    auto& sp = sc.platform.sphere;
    ctx.param("world", cfg_.world,
              "World YAML: path, or a name in config/worlds (lab, corridor, tactical)");
    ctx.choice_param(
        "platform", cfg_.platform, {"sphere", "wheeled", "static_tilt", "rotating"},
        "Robot: sphere (PERAL), wheeled / static_tilt (mecanum base), rotating (quadruped)");
    // Every default below is the chosen platform's as built (components/sim/PLATFORMS.md).
    sim::PlatformKind kind = sim::PlatformKind::Sphere;
    if (!sim::parse_platform_kind(cfg_.platform, kind))
      ctx.fail_param("platform", "unknown platform");
    sc.platform = sim::platform_defaults(kind);
    ctx.param("start", cfg_.start, "Start pose [x, y, yaw] overriding the world's", "m, m, deg",
              Range::closed(-1e4, 1e4));
    ctx.param("wheel_radius", sp.wheel_radius,
              "drive/wheels convention r (sphere: its wheels; = the controller's)", "m",
              Range::positive(1.0));
    ctx.param("wheel_track", sp.wheel_track,
              "drive/wheels convention d (sphere: its wheels; = the controller's)", "m",
              Range::positive(5.0));
    ctx.param("shell_radius", sp.shell_radius, "Sphere: shell radius R_s", "m",
              Range::positive(5.0));
    ctx.param("shell_mass", sp.shell_mass, "Sphere: shell mass M", "kg", Range::closed(0, 1e3));
    ctx.param("unit_mass", sp.unit_mass, "Sphere: drive unit (pendulum) mass m", "kg",
              Range::positive(1e3));
    ctx.param("unit_com_offset", sp.unit_com_offset, "Sphere: unit COM distance l below the centre",
              "m", Range::closed(0, 5.0));
    ctx.param("unit_inertia", sp.unit_inertia, "Sphere: unit inertia about its COM", "kg m^2",
              Range::closed(0, 1e3));
    ctx.param("rolling_resistance", sp.rolling_resistance, "Sphere: viscous rolling resistance c_r",
              "N m s/rad", Range::closed(0, 1e3));
    ctx.param("speed_loop_gain", sp.speed_loop_gain,
              "Wheel-speed loop gain (shell torque per rad/s)", "N m s/rad", Range::closed(0, 1e3));
    ctx.param("max_torque", sp.max_torque, "Sphere: shell torque saturation", "N m",
              Range::positive(1e3));
    ctx.param("motor_lag", sp.motor_lag, "First-order lag of the wheel-speed set points", "s",
              Range::closed(0, 10.0));
    ctx.param("max_wheel_speed", sp.max_wheel_speed,
              "Sphere: set-point clamp = motor no-load speed at the battery", "rad/s",
              Range::positive(1e3));
    // Drive as built (PLATFORMS.md "Drive as built"): on by default, as the real robots have them.
    ctx.param("deadband", sp.deadband,
              "Sphere: set points below this are not driven (motor start speed)", "rad/s",
              Range::closed(0, 1e3));
    ctx.param("motor_stall_torque", sp.motor_stall_torque,
              "Sphere: per motor at the battery (speed-torque line; 0 = none)", "N m",
              Range::closed(0, 100.0));
    ctx.param("firmware_period", sp.firmware_period,
              "Sphere: board speed-loop period on encoder counts (0 = continuous)", "s",
              Range::closed(0, 0.1));
    ctx.param("encoder_cpr", sp.encoder_cpr,
              "Sphere: encoder counts per wheel revolution (0 = exact)", "counts",
              Range::closed(0, 1e7));
    ctx.param("traction_mu", sp.traction_mu,
              "Sphere: wheel-shell friction coefficient (0 = rigid wheels)", "",
              Range::closed(0, 3.0));
    ctx.param("slip_stiffness", sp.slip_stiffness, "Sphere: creep slip s = F / (slip_stiffness N)",
              "", Range::positive());
    ctx.param("command_latency", sc.link.latency, "drive/wheels -> board: serial frame + USB", "s",
              Range::closed(0, 1.0));
    ctx.param("feedback_rate", sc.feedback_rate, "drive/feedback (WHEEL_FB) rate", "Hz",
              Range::closed(0, 1e3));
    ctx.param("feedback_latency", feedback_latency_, "board -> host delay of drive/feedback", "s",
              Range::closed(0, 1.0));
    ctx.param("lidar_latency", lidar_latency_,
              "Frame end -> lidar/raw delivery (last packet + the odometry's processing)", "s",
              Range::closed(0, 1.0));
    ctx.param("imu_latency", imu_latency_, "IMU sample -> imu delivery (UDP)", "s",
              Range::closed(0, 1.0));
    ctx.param("ideal_drive", ideal_drive_,
              "No drive effects or latencies (deadband, slip, quantisation, loop period, delays): "
              "for comparisons only");
    cfg_.lidar_offset = {sc.platform.lidar_offset.x(), sc.platform.lidar_offset.y(),
                         sc.platform.lidar_offset.z()};
    ctx.param("lidar_offset", cfg_.lidar_offset,
              "LiDAR optical centre from the pivot, unit/base frame [x, y, z]", "m",
              Range::closed(-10.0, 10.0));
    ctx.param("base_height", sc.platform.base_height, "Mecanum: pivot height above the floor", "m",
              Range::closed(0, 10.0));
    auto& mc = sc.platform.mecanum;
    ctx.param("mecanum_roller_efficiency", mc.roller_efficiency,
              "Mecanum: forward speed / r w (roller slip)", "", Range::positive(1.0));
    ctx.param("mecanum_yaw_efficiency", mc.yaw_efficiency, "Mecanum: yaw rate / kinematic yaw rate",
              "", Range::positive(1.0));
    ctx.param("mecanum_friction", mc.friction,
              "Mecanum: roller-floor friction coefficient (slope limit atan(mu/sqrt 2))", "",
              Range::closed(0, 3.0));
    ctx.param("mecanum_motor_lag", mc.motor_lag, "Mecanum: wheel speed-loop time constant", "s",
              Range::closed(0, 10.0));
    ctx.param("mecanum_deadband", mc.deadband,
              "Mecanum: wheel set points below this are not driven", "rad/s",
              Range::closed(0, 1e3));
    auto& qc = sc.platform.quadruped;
    ctx.param("gait_frequency", qc.gait_frequency, "Quadruped: trot cycle frequency", "Hz",
              Range::closed(0, 50.0));
    ctx.param("gait_bob", qc.bob_amplitude,
              "Quadruped: body height bob amplitude (at 2 x gait frequency)", "m",
              Range::closed(0, 1.0));
    ctx.param("gait_roll", qc.roll_amplitude,
              "Quadruped: body roll amplitude at the gait frequency", "rad", Range::closed(0, 1.5));
    ctx.param("gait_pitch", qc.pitch_amplitude,
              "Quadruped: body pitch amplitude at the gait frequency", "rad",
              Range::closed(0, 1.5));
    ctx.param("velocity_lag", qc.velocity_lag, "Quadruped: body-velocity tracking time constant",
              "s", Range::closed(0, 10.0));
    ctx.param("tilt_deg", sc.platform.tilt_deg, "static_tilt: LiDAR pitch, > 0 nose down", "deg",
              Range::closed(-90.0, 90.0));
    ctx.param("rotate_axis", cfg_.rotate_axis,
              "rotating: spin axis in the base frame (IMU stays on the base)", "",
              Range::closed(-1e3, 1e3));
    ctx.param("rotate_rate", sc.platform.rotate_rate,
              "rotating: spin rate; mount angle = rotate_rate * sim time", "rad/s",
              Range::closed(-100.0, 100.0));
    ctx.param("vibration", sc.platform.vibration,
              "Mecanum: chassis vibration (roller passes) at 0.5 m/s", "rad",
              Range::closed(0, 1.0));
    ctx.param("lidar_enabled", cfg_.lidar_enabled, "Cast LiDAR rays (off: IMU + truth only)");
    ctx.param("points_per_second", sc.lidar.points_per_second, "MID360 emission rate", "1/s",
              Range::positive(2e6));
    ctx.param("frame_rate", sc.lidar.frame_rate, "MID360 frame rate", "Hz",
              Range::closed(1.0, 100.0));
    auto& rm = sc.lidar.returns;
    ctx.param("max_range", rm.max_range, "MID360 range ceiling (datasheet: 70 m @ 80 %)", "m",
              Range::positive(1e3));
    ctx.param("range_noise", rm.range_noise,
              "MID360 range noise at normal incidence, strong return (1 sigma)", "m",
              Range::closed(0, 10.0));
    ctx.param("detection_range", rm.reference_range,
              "MID360 range with 50 % detection on a 10 % target at normal incidence", "m",
              Range::positive(1e3));
    ctx.param("beam_divergence", rm.beam_divergence,
              "MID360 beam divergence (range spread on inclined surfaces)", "rad",
              Range::closed(0, 0.1));
    ctx.param(
        "ideal_returns", ideal_returns_,
        "Every hit within range returns (no incidence/reflectivity loss): for comparisons only");
    ctx.param("lidar_frame", cfg_.lidar_frame, "frame_id of lidar/raw and imu");
    ctx.param("imu_rate", sc.imu.rate, "IMU rate (also the simulator's publish tick)", "Hz",
              Range::closed(1.0, 1e4));
    ctx.param("gyro_noise_density", sc.imu.gyro_noise_density, "Gyro white noise", "rad/s/sqrt(Hz)",
              Range::closed(0, 1e3));
    ctx.param("accel_noise_density", sc.imu.accel_noise_density, "Accelerometer white noise",
              "m/s^2/sqrt(Hz)", Range::closed(0, 1e3));
    ctx.param("gyro_bias_walk", sc.imu.gyro_bias_walk, "Gyro bias random walk", "rad/s^2/sqrt(Hz)",
              Range::closed(0, 1e3));
    ctx.param("accel_bias_walk", sc.imu.accel_bias_walk, "Accelerometer bias random walk",
              "m/s^3/sqrt(Hz)", Range::closed(0, 1e3));
    ctx.param(
        "imu_lever_arm", imu_lever_,
        "IMU origin in the LiDAR (mount) frame [x, y, z]; MID360 chip: [0.011, 0.02329, -0.04412]",
        "m", Range::closed(-10.0, 10.0));
    ctx.param("imu_rpy", imu_rpy_, "IMU axes in the LiDAR (mount) frame [roll, pitch, yaw] (ZYX)",
              "rad", Range::closed(-2 * M_PI, 2 * M_PI));
    ctx.param("imu_time_offset", sc.imu.time_offset,
              "IMU stamp minus true time (odometry: imu_time_offset = minus this)", "s",
              Range::closed(-1.0, 1.0));
    if (imu_lever_.size() != 3) ctx.fail_param("imu_lever_arm", "needs 3 numbers [x, y, z]");
    if (imu_rpy_.size() != 3) ctx.fail_param("imu_rpy", "needs 3 numbers [roll, pitch, yaw]");
    sc.imu.lever_arm = Eigen::Vector3d(imu_lever_[0], imu_lever_[1], imu_lever_[2]);
    sc.imu.rpy = Eigen::Vector3d(imu_rpy_[0], imu_rpy_[1], imu_rpy_[2]);
    ctx.param("dynamics_rate", sc.dynamics_rate, "Internal RK4 rate", "Hz",
              Range::closed(10.0, 1e5));
    ctx.param("ground_truth_rate", sc.ground_truth_rate, "sim/ground_truth and sim/odom rate", "Hz",
              Range::closed(0.1, 1e4));
    setup();
  }

  void start() override {
    if (ctx_->dry_run()) return;
    t0_ = ctx_->now();
  }

 private:
  // Values are bound by now (the host assigns each param as it is declared).
  void setup() {
    Context& ctx = *ctx_;
    auto& sc = sim_cfg_;
    sc.platform.mecanum.command_radius = sc.platform.quadruped.command_radius =
        sc.platform.sphere.wheel_radius;
    sc.platform.mecanum.command_track = sc.platform.quadruped.command_track =
        sc.platform.sphere.wheel_track;
    if (cfg_.lidar_offset.size() != 3) ctx.fail_param("lidar_offset", "expected [x, y, z]");
    sc.platform.lidar_offset = {cfg_.lidar_offset[0], cfg_.lidar_offset[1], cfg_.lidar_offset[2]};
    if (cfg_.rotate_axis.size() != 3) ctx.fail_param("rotate_axis", "expected [x, y, z]");
    sc.platform.rotate_axis = {cfg_.rotate_axis[0], cfg_.rotate_axis[1], cfg_.rotate_axis[2]};
    if (!cfg_.start.empty()) {
      if (cfg_.start.size() != 3) ctx.fail_param("start", "expected [x, y, yaw_deg]");
      sc.start = sim::Pose2D{cfg_.start[0], cfg_.start[1], cfg_.start[2] * M_PI / 180.0};
    }
    sc.lidar_enabled = cfg_.lidar_enabled;
    // Bounds of single params are their Range (configure()); what depends on two params is here.
    auto& sp = sc.platform.sphere;
    if (sp.deadband > sp.max_wheel_speed)
      ctx.fail_param("deadband", "must be <= max_wheel_speed (" +
                                     std::to_string(sp.max_wheel_speed) + " rad/s), got " +
                                     std::to_string(sp.deadband));
    if (sc.platform.mecanum.deadband > sc.platform.mecanum.max_wheel_speed)
      ctx.fail_param("mecanum_deadband", "must be <= the mecanum wheel speed limit (" +
                                             std::to_string(sc.platform.mecanum.max_wheel_speed) +
                                             " rad/s), got " +
                                             std::to_string(sc.platform.mecanum.deadband));
    if (ideal_drive_) {
      sp = sim::ideal_drive(sp);
      sc.platform.mecanum.deadband = 0;
      sc.platform.encoder_cpr = 0;
      sc.link.latency = feedback_latency_ = lidar_latency_ = imu_latency_ = 0;
    }
    if (const std::string why = sim::validate_platform(sc.platform); !why.empty())
      ctx.fail_param("lidar_offset", why);
    sc.lidar.returns.enabled = !ideal_returns_;
    const std::string path = sim::World::resolve(cfg_.world);
    if (path.empty())
      ctx.fail_param("world",
                     "world '" + cfg_.world + "' not found (a path, or a name in config/worlds)");

    cloud_pub_ = ctx.publish<sensor_msgs::msg::PointCloud2>("lidar/raw", Qos::sensor());
    imu_pub_ = ctx.publish<sensor_msgs::msg::Imu>("imu", Qos::sensor(200));
    gt_pub_ = ctx.publish<msg::GroundTruth>("sim/ground_truth", Qos::state());
    odom_pub_ = ctx.publish<nav_msgs::msg::Odometry>("sim/odom", Qos::state());
    fb_pub_ = ctx.publish<msg::WheelCommand>("drive/feedback", Qos::sensor(20));
    ctx.subscribe<msg::WheelCommand>(
        "drive/wheels", [this](const std::shared_ptr<const msg::WheelCommand>& m) {
          if (sim_) sim_->set_wheels(m->left(), m->right());  // held until the next command
          ++commands_;
        });
    // The world file and the timers are checked in `peral check` too (same errors as `run`).
    try {
      world_ = std::make_unique<sim::World>(sim::World::load(path));
    } catch (const sim::WorldError& e) {
      ctx.fail_param("world", e.what());
    }
    // With delayed outputs the tick runs at the dynamics rate so every delay holds to 1 step.
    const bool delayed = lidar_latency_ > 0 || imu_latency_ > 0 || feedback_latency_ > 0;
    ctx.timer(delayed ? 1.0 / sc.dynamics_rate : 1.0 / sc.imu.rate, [this] { tick(); });
    ctx.timer(1.0, [this] { report(); });
    if (ctx.dry_run()) return;  // the ray caster (Embree BVH) only for a run
    sim_ = std::make_unique<sim::Simulator>(*world_, sc, ctx.seed());
  }

  void tick() {
    out_.clear();
    const double t = (ctx_->now() - t0_).sec();
    sim_->advance_to(t, out_);
    for (const auto& g : out_.truth) publish_truth(g);
    // Robot-side outputs are delivered when they would reach the host on the real robot.
    for (auto& s : out_.imu) imu_q_.push_back({t + imu_latency_, s});
    for (auto& f : out_.frames) frame_q_.push_back({t + lidar_latency_, std::move(f)});
    for (auto& f : out_.feedback) fb_q_.push_back({t + feedback_latency_, f});
    release(imu_q_, t, [this](const sim::ImuSample& s) { publish_imu(s); });
    release(frame_q_, t, [this](const sim::LidarFrame& f) { publish_frame(f); });
    release(fb_q_, t, [this](const sim::WheelFeedback& f) { publish_feedback(f); });
  }

  template <class T>
  struct Delayed {
    double release;  ///< [s] sim time of delivery
    T item;
  };
  template <class T, class F>
  static void release(std::deque<Delayed<T>>& q, double t, F&& publish) {
    while (!q.empty() && q.front().release <= t + 1e-9) {
      publish(q.front().item);
      q.pop_front();
    }
  }

  void publish_feedback(const sim::WheelFeedback& f) {
    msg::WheelCommand m;
    m.header(make_header(stamp(f.t), "base"));
    m.left(f.left);
    m.right(f.right);
    m.mode(0);  // board status ok
    fb_pub_.publish(std::move(m));
  }

  Time stamp(double t) const { return t0_ + Time::from_sec(t); }

  void publish_imu(const sim::ImuSample& s) {
    sensor_msgs::msg::Imu m;
    m.header(make_header(stamp(s.t), cfg_.lidar_frame));
    m.orientation().w(1.0);
    m.orientation_covariance()[0] = -1.0;  // no orientation estimate (ROS convention)
    m.angular_velocity(to_msg_vec(s.gyro));
    m.linear_acceleration(to_msg_vec(s.accel));
    const auto& ic = sim_cfg_.imu;
    const double vg = ic.gyro_noise_density * ic.gyro_noise_density * ic.rate;
    const double va = ic.accel_noise_density * ic.accel_noise_density * ic.rate;
    for (int i = 0; i < 3; ++i) {
      m.angular_velocity_covariance()[4 * i] = vg;
      m.linear_acceleration_covariance()[4 * i] = va;
    }
    imu_pub_.publish(std::move(m));
  }

  void publish_truth(const sim::GroundTruthSample& g) {
    const auto& s = g.state;
    msg::GroundTruth m;
    m.header(make_header(stamp(g.t), "world"));
    m.robot(to_msg(s.robot));
    m.lidar(to_msg(s.lidar));
    m.twist().linear().x(s.speed);
    m.twist().angular().z(s.yaw_rate);
    m.unit_pitch(s.unit_pitch);
    m.unit_roll(s.unit_roll);
    m.wheel_left(s.wheel_left);
    m.wheel_right(s.wheel_right);
    m.motor_power(s.motor_power);
    gt_pub_.publish(std::move(m));

    // sim/odom: same convention as odom (position = pivot, orientation = attitude of the frame
    // the odometry tracks: the LiDAR's, or on `rotating` the fixed mount/IMU frame that
    // lidar_ingest de-rotates into), twist in that (child) frame.
    nav_msgs::msg::Odometry o;
    o.header(make_header(stamp(g.t), "world"));
    o.child_frame_id(cfg_.lidar_frame);
    Eigen::Isometry3d T = s.imu;
    T.translation() = s.robot.translation();
    o.pose().pose(to_msg(T));
    const Eigen::Matrix3d Rt = s.imu.linear().transpose();
    const Eigen::Vector3d v_world = s.robot.linear() * Eigen::Vector3d(s.speed, 0, 0);
    o.twist().twist().linear(to_msg_vec(Rt * v_world));
    o.twist().twist().angular(to_msg_vec(Rt * g.imu_angular_velocity));
    odom_pub_.publish(std::move(o));
  }

  void publish_frame(const sim::LidarFrame& f) {
    static_assert(sizeof(sim::LidarPoint) == sizeof(PointXYZIT));
    // make_cloud's layout with the points copied once, straight into the message.
    const auto st = to_msg(stamp(f.stamp));
    sensor_msgs::msg::PointCloud2 m = make_cloud({}, cfg_.lidar_frame, st.sec(), st.nanosec());
    const std::size_t n = f.points.size();
    m.width(static_cast<std::uint32_t>(n));
    m.row_step(static_cast<std::uint32_t>(n * sizeof(PointXYZIT)));
    std::vector<std::uint8_t> data(n * sizeof(PointXYZIT));
    if (n) std::memcpy(data.data(), f.points.data(), data.size());
    m.data(std::move(data));
    cloud_pub_.publish(std::move(m));
    ++frames_;
    points_ += f.points.size();
  }

  void report() {
    const double pf = frames_ ? double(points_) / double(frames_) : 0.0;
    const auto& s = sim_->truth();
    ctx_->report(DiagLevel::Ok, "simulating " + world_->name + " (" + cfg_.platform + ")",
                 {{"frames", double(frames_)},
                  {"points_per_frame", pf},
                  {"wheel_commands", double(commands_)},
                  {"x", s.robot.translation().x()},
                  {"y", s.robot.translation().y()}});
  }

  Context* ctx_{nullptr};
  SimComponentConfig cfg_;
  sim::SimConfig sim_cfg_;
  std::vector<double> imu_lever_{0, 0, 0}, imu_rpy_{0, 0, 0};
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::Simulator> sim_;
  sim::SimOutput out_;
  bool ideal_returns_{false}, ideal_drive_{false};
  // Latencies (PLATFORMS.md "Drive as built"): MID360 UDP ~1 ms; the odometry's processing 2.0 ms
  // per frame (components/odometry/README.md); board feedback over the same serial/USB link.
  double lidar_latency_{0.003}, imu_latency_{0.001}, feedback_latency_{0.0025};
  std::deque<Delayed<sim::ImuSample>> imu_q_;
  std::deque<Delayed<sim::LidarFrame>> frame_q_;
  std::deque<Delayed<sim::WheelFeedback>> fb_q_;
  Time t0_{};
  Publisher<sensor_msgs::msg::PointCloud2> cloud_pub_;
  Publisher<sensor_msgs::msg::Imu> imu_pub_;
  Publisher<msg::GroundTruth> gt_pub_;
  Publisher<nav_msgs::msg::Odometry> odom_pub_;
  Publisher<msg::WheelCommand> fb_pub_;
  std::uint64_t frames_{0}, points_{0}, commands_{0};
};

}  // namespace
}  // namespace peral::sim

PERAL_REGISTER_COMPONENT(
    peral::sim::SimComponent, "sim",
    "Simulated robot: world, sphere/baseline platforms, MID360 LiDAR, IMU, ground truth")
