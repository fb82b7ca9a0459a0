// controller: 100 Hz drive loop. Reads odometry, the reference / plan, cmd/manual, map coverage and
// diagnostics; runs the DriveController core; publishes drive/wheels and controller/excitation.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "peral/component.hpp"
#include "peral/controller/drive_controller.hpp"
#include "peral/controller/ground_coverage.hpp"
#include "peral/controller/near_ground_cells.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/util/octree_bytes.hpp"

namespace peral::controller {

class ControllerComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    declare_params(ctx);
    core_ = std::make_unique<DriveController>(cfg_, ctx.seed());
    wheels_pub_ = ctx.publish<peral::msg::WheelCommand>("drive/wheels", Qos::state());
    exc_pub_ = ctx.publish<peral::msg::ExcitationState>("controller/excitation", Qos::sensor(20));

    const bool fast = pose_source_ == "fast";
    ctx.subscribe<nav_msgs::msg::Odometry>(
        fast ? "odom/fast" : "odom",
        [this](const std::shared_ptr<const nav_msgs::msg::Odometry>& m) { on_odom(*m); },
        fast ? Qos::sensor(50) : Qos::state());
    ctx.subscribe<peral::msg::Reference>(
        "reference",
        [this](const std::shared_ptr<const peral::msg::Reference>& m) { on_reference(*m); },
        Qos::latched());
    ctx.subscribe<nav_msgs::msg::Path>(
        "plan", [this](const std::shared_ptr<const nav_msgs::msg::Path>& m) { on_plan(*m); },
        Qos::latched());
    ctx.subscribe<geometry_msgs::msg::Twist>(
        "cmd/manual", [this](const std::shared_ptr<const geometry_msgs::msg::Twist>& m) {
          if (!core_->manual(now(), {m->linear().x(), m->angular().z()})) ++bad_manual_;
        });
    ctx.subscribe<peral::msg::Diagnostics>(
        "diagnostics",
        [this](const std::shared_ptr<const peral::msg::Diagnostics>& m) { on_diag(*m); },
        Qos::state(100));
    // Adaptive need from the robot's own map only (never map/stats completeness, which is
    // scored against a reference survey the real robot does not have).
    if (cfg_.excitation.mode == ExcitationMode::Adaptive) {
      ctx.subscribe<peral::msg::Octomap>(
          "map/octomap",
          [this](const std::shared_ptr<const peral::msg::Octomap>& m) { on_octomap(*m); },
          Qos::latched());
      ctx.timer(0.5, [this] { update_coverage(); });
    }
    ctx.timer(1.0 / rate_, [this] { tick(); });
    ctx.timer(1.0, [this] { report(false); });
  }

 private:
  void declare_params(Context& ctx) {
    std::string mode = "trajectory", exc = "off";
    ctx.choice_param("mode", mode, {"trajectory", "goal"},
                     "Follow the reference trajectory or the planned path");
    cfg_.mode = mode == "goal" ? DriveMode::Goal : DriveMode::Trajectory;
    ctx.param("rate", rate_, "Control rate", "Hz", Range::closed(10.0, 1000.0));
    ctx.choice_param("pose_source", pose_source_, {"odom", "fast"},
                     "odom: LiDAR-rate estimate held between frames; fast: IMU-rate odom/fast");
    ctx.param("extrapolate_pose", cfg_.extrapolate_pose,
              "Predict the pose from its stamp to now with the last command");
    ctx.param("wheel_radius", cfg_.drive.wheel_radius, "Drive wheel radius r", "m",
              Range::positive(1.0));
    ctx.param("wheel_track", cfg_.drive.wheel_track, "Distance between the drive wheels d", "m",
              Range::positive(5.0));
    ctx.param("max_wheel_speed", cfg_.drive.max_wheel_speed, "Wheel speed limit", "rad/s",
              Range::positive(1e3));
    ctx.param("max_wheel_accel", cfg_.drive.max_wheel_accel, "Wheel acceleration limit", "rad/s^2",
              Range::positive(1e5));
    ctx.param("max_v", cfg_.max_v, "Forward speed limit", "m/s", Range::positive(10.0));
    ctx.param("max_w", cfg_.max_w, "Yaw rate limit", "rad/s", Range::positive(100.0));
    cfg_.tracking.max_v = cfg_.max_v;
    cfg_.tracking.max_w = cfg_.max_w;
    auto gains = [&ctx](const std::string& p, PidGains& g) {
      ctx.param(p + "_kp", g.kp, "PID proportional gain, " + p + " error");
      ctx.param(p + "_ki", g.ki, "PID integral gain, " + p + " error");
      ctx.param(p + "_kd", g.kd, "PID derivative gain, " + p + " error");
      ctx.param(p + "_i_limit", g.i_limit, "Bound on the integral term, " + p + " error");
    };
    gains("along", cfg_.tracking.along);
    gains("cross", cfg_.tracking.cross);
    gains("heading", cfg_.tracking.heading);
    ctx.param("lookahead", cfg_.pursuit.lookahead, "Goal mode: pure-pursuit lookahead", "m",
              Range::positive(100.0));
    ctx.param("goal_speed", cfg_.pursuit.speed, "Goal mode: cruise speed", "m/s",
              Range::positive(10.0));
    ctx.param("goal_tolerance", cfg_.pursuit.goal_tolerance,
              "Goal mode: stop this close to the goal", "m", Range::positive(100.0));
    // Oscillation shaping.
    auto& e = cfg_.excitation;
    ctx.choice_param("excitation", exc, {"off", "fixed", "adaptive"}, "Oscillation shaping mode");
    e.mode = exc == "fixed"      ? ExcitationMode::Fixed
             : exc == "adaptive" ? ExcitationMode::Adaptive
                                 : ExcitationMode::Off;
    ctx.param("excitation_amplitude", e.amplitude,
              "Fixed mode: excitation amplitude (peak added speed)", "m/s", Range::closed(0, 10.0));
    ctx.param("max_added_speed", e.max_added_speed, "Hard bound on the added speed", "m/s",
              Range::closed(0, 10.0));
    ctx.param("yaw_amplitude", e.yaw_amplitude, "Added yaw-rate amplitude per unit speed amplitude",
              "rad/m", Range::closed(0, 100.0));
    ctx.param("max_added_yaw_rate", e.max_added_yaw_rate, "Hard bound on the added yaw rate",
              "rad/s", Range::closed(0, 100.0));
    ctx.param("max_pitch", e.max_pitch, "Hard bound on the predicted drive-unit pitch", "rad",
              Range::positive(1.5));
    ctx.param("pitch_margin", e.pitch_margin,
              "Share of max_pitch the worst-case steady-state excitation pitch may use", "",
              Range::positive(1.0));
    ctx.param("envelope_share", e.envelope_share,
              "Share of max_pitch the predicted free-oscillation envelope may reach (margin for "
              "the unmodelled drive lag)",
              "", Range::positive(1.0));
    ctx.param("band_low", e.band_low,
              "Excitation band, low edge (0: the pitch model's half-power band)", "Hz",
              Range::closed(0, 1e3));
    ctx.param("band_high", e.band_high,
              "Excitation band, high edge (0: the pitch model's half-power band)", "Hz",
              Range::closed(0, 1e3));
    ctx.param("components", e.components, "Number of sinusoids", "", Range::closed(1, 64));
    ctx.param("linewidth", e.linewidth, "Phase-diffusion line width (non-periodicity)", "Hz",
              Range::closed(0, 1e3));
    ctx.param("adaptive_min", e.adaptive_min, "Adaptive mode: amplitude at no need", "m/s",
              Range::closed(0, 10.0));
    ctx.param("adaptive_max", e.adaptive_max, "Adaptive mode: amplitude at full need", "m/s",
              Range::closed(0, 10.0));
    ctx.param("coverage_target", e.coverage_target,
              "Adaptive: no excitation at or above this near-ground coverage", "",
              Range::closed(0, 1.0));
    ctx.param("coverage_full_need", e.coverage_full_need,
              "Adaptive: full excitation at or below this coverage", "", Range::closed(0, 1.0));
    ctx.param("error_limit", e.error_limit,
              "Adaptive: excitation fades to 0 at this tracking error", "m",
              Range::positive(100.0));
    ctx.param("curvature_limit", e.curvature_limit,
              "Adaptive: excitation fades to 0 at this curvature", "1/m", Range::positive(1e3));
    ctx.choice_param(
        "coverage_source", coverage_source_, {"auto", "octomap"},
        "Adaptive: near-ground coverage of the robot's own map/octomap around it (auto = octomap)");
    ctx.param("coverage_radius", coverage_cfg_.radius,
              "Adaptive/octomap: radius of the coverage annulus", "m", Range::positive(100.0));
    // The robot's own model (PLATFORMS.md build): the pitch predictor and the excitation band
    // follow from it unless pitch_gain / pitch_freq / band_* are given explicitly.
    SphereModel robot;
    ctx.param("robot_shell_radius", robot.shell_radius, "Robot model: shell radius R", "m",
              Range::positive(5.0));
    ctx.param("robot_shell_mass", robot.shell_mass, "Robot model: shell mass M", "kg",
              Range::closed(0, 1e3));
    ctx.param("robot_unit_mass", robot.unit_mass, "Robot model: drive-unit mass m", "kg",
              Range::positive(1e3));
    ctx.param("robot_unit_com_offset", robot.unit_com_offset,
              "Robot model: unit COM below the shell centre l", "m", Range::positive(5.0));
    ctx.param("robot_unit_inertia", robot.unit_inertia,
              "Robot model: unit pitch inertia about its COM", "kg m^2", Range::closed(0, 1e3));
    double pitch_gain = 0.0, pitch_freq = 0.0;
    ctx.param("pitch_damping", e.pitch.damping, "Pitch predictor: damping ratio", "",
              Range::closed(0, 10.0));
    ctx.param("pitch_gain", pitch_gain,
              "Pitch predictor: quasi-static pitch per acceleration k (0: from the robot model)",
              "rad/(m/s^2)", Range::closed(0, 100.0));
    ctx.param("pitch_freq", pitch_freq,
              "Pitch predictor: resonance (0: locked-wheel mode of the robot model)", "Hz",
              Range::closed(0, 1e3));
    e.pitch = pitch_model(robot, e.pitch.damping);
    if (pitch_gain > 0.0) e.pitch.gain = pitch_gain;
    if (pitch_freq > 0.0) e.pitch.natural_freq = pitch_freq;
    const bool auto_band = e.band_low <= 0.0 && e.band_high <= 0.0;
    if (!auto_band && !(e.band_low > 0.0 && e.band_high >= e.band_low))
      ctx.fail_param("band_high",
                     "need 0 < band_low <= band_high (or both 0: derived from the pitch model)");
    // Safety.
    ctx.param("odom_timeout", cfg_.safety.odom_timeout, "Odometry older than this stops the wheels",
              "s", Range::positive(60.0));
    ctx.param("max_position_var", cfg_.safety.max_position_var,
              "Odometry x/y variance above this = degraded", "m^2", Range::positive());
    ctx.param("watchdog_max_speed", cfg_.safety.max_speed,
              "Odometry moving or reporting faster than this is implausible: stop", "m/s",
              Range::positive(1e3));
    ctx.param("watchdog_max_rate", cfg_.safety.max_rate,
              "Odometry attitude changing faster than this is implausible: stop", "rad/s",
              Range::positive(1e3));
    ctx.param("watchdog_healthy_for", cfg_.safety.healthy_for,
              "Plausible, valid odometry needed before resuming after an implausible jump", "s",
              Range::closed(0, 60.0));
    ctx.param("manual_timeout", cfg_.manual_timeout, "cmd/manual holds this long", "s",
              Range::positive(60.0));
    ctx.param("manual_ignores_odometry", cfg_.manual_ignores_odometry,
              "Allow manual driving with stale/degraded odometry");
    ctx.param("odometry_component", odometry_component_,
              "Component whose ERROR diagnostics mean degraded odometry");
    ctx.param("watch_components", watch_, "Components whose ERROR diagnostics stop the drive");
  }

  double now() const { return ctx_->now().sec(); }

  void on_odom(const nav_msgs::msg::Odometry& m) {
    const auto& p = m.pose().pose();
    const auto& q = p.orientation();
    const Pose2 pose{p.position().x(), p.position().y(),
                     yaw_from_quaternion(q.x(), q.y(), q.z(), q.w())};
    const auto& c = m.pose().covariance();
    const double var = std::max(c[0], c[7]);
    if (!core_->odometry(now(), from_msg(m.header().stamp()).sec(), pose, var)) ++bad_odom_;
    pose_ = pose;
    // LiDAR pitch about its y axis (> 0 nose down) and its rate (twist is in the LiDAR frame):
    // the excitation's pitch bound acts on the measured attitude.
    const Eigen::Quaterniond qd(q.w(), q.x(), q.y(), q.z());
    const Eigen::Matrix3d R = qd.normalized().toRotationMatrix();
    core_->attitude(std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), m.twist().twist().angular().y(),
                    std::max(0.0, now() - from_msg(m.header().stamp()).sec()));
    const auto& v = m.twist().twist().linear();
    if (!core_->safety().plausibility(
            now(), {from_msg(m.header().stamp()).sec(), p.position().x(), p.position().y(),
                    p.position().z(), q.w(), q.x(), q.y(), q.z(),
                    std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z())}))
      ctx_->log().warn("odometry implausible: {}", core_->safety().implausible_reason());
  }

  void on_reference(const peral::msg::Reference& m) {
    std::vector<RefSample> s;
    s.reserve(m.samples().size());
    for (const auto& r : m.samples()) s.push_back({r.t(), r.x(), r.y(), r.yaw(), r.v(), r.w()});
    std::string why;
    if (!core_->set_reference(std::move(s), from_msg(m.header().stamp()).sec(), &why))
      ctx_->report(DiagLevel::Warn, "reference '" + m.name() + "' rejected: " + why);
    else
      ctx_->log().info("reference '{}' with {} samples", m.name(), m.samples().size());
  }

  void on_plan(const nav_msgs::msg::Path& m) {
    std::vector<Pose2> path;
    for (const auto& p : m.poses())
      path.push_back({p.pose().position().x(), p.pose().position().y(), 0.0});
    core_->set_plan(path);
  }

  void on_diag(const peral::msg::Diagnostics& d) {
    if (d.component() == ctx_->name()) return;
    const bool error = d.level() == peral::msg::Diagnostics_Constants::ERROR;
    if (d.component() == odometry_component_) core_->safety().set_odometry_degraded(error);
    if (std::find(watch_.begin(), watch_.end(), d.component()) != watch_.end())
      core_->safety().diagnostics(d.component(), error);
  }

  void on_octomap(const peral::msg::Octomap& m) {
    // Outside bytes: only the near-ground band GroundCoverage samples is decoded, no OcTree is
    // built (NearGroundCells: a total decoder that refuses truncated or malformed trees).
    if (m.data().empty() || !util::octree_resolution_ok(m.resolution())) {
      ++bad_map_;
      return;
    }
    auto c = NearGroundCells::from_binary(m.data().data(), m.data().size(), m.resolution(),
                                          coverage_cfg_);
    if (!c) {
      ++bad_map_;
      return;
    }
    cells_ = std::move(c);
  }

  void update_coverage() {
    double c = -1.0;
    if (cells_) c = GroundCoverage::compute(*cells_, pose_.x, pose_.y, coverage_cfg_);
    coverage_ = c;
    core_->set_coverage(c);
  }

  void tick() {
    const Time t = ctx_->now();
    const DriveOutput o = core_->step(t.sec());
    peral::msg::WheelCommand w;
    w.header(make_header(t, "base"));
    w.left(o.wheels.left);
    w.right(o.wheels.right);
    w.mode(static_cast<std::uint8_t>(o.mode));
    wheels_pub_.publish(std::move(w));
    peral::msg::ExcitationState e;
    e.header(make_header(t, "base"));
    e.amplitude(o.excitation.amplitude);
    e.added_v(o.excitation.added_v);
    e.added_w(o.excitation.added_w);
    e.predicted_pitch(o.excitation.predicted_pitch);
    e.phase(o.excitation.phase);
    e.mode(static_cast<std::uint8_t>(cfg_.excitation.mode));
    exc_pub_.publish(std::move(e));
    if (o.active && o.mode == DriveMode::Trajectory) {
      err_sum_ += o.tracking.error;
      err_max_ = std::max(err_max_, o.tracking.error);
      ++err_n_;
    }
    if (o.stop != last_stop_ || o.mode != last_mode_ || o.finished != last_finished_) {
      last_stop_ = o.stop;
      last_mode_ = o.mode;
      last_finished_ = o.finished;
      report(true);
    }
  }

  void report(bool changed) {
    const auto& c = core_->counters();
    std::string text = last_stop_ != StopReason::None
                           ? std::string("stopped: ") + to_string(last_stop_)
                       : last_mode_ == DriveMode::Manual ? "manual"
                       : last_finished_                  ? "done"
                                        : (cfg_.mode == DriveMode::Goal ? "goal" : "trajectory");
    if (last_stop_ == StopReason::UpstreamFailed)
      text += " (" + core_->safety().failed_component() + ")";
    if (last_stop_ == StopReason::OdometryImplausible)
      text += " (" + core_->safety().implausible_reason() + ")";
    if (changed) ctx_->log().info("{}", text);
    ctx_->report(last_stop_ == StopReason::None || last_stop_ == StopReason::NoOdometry
                     ? DiagLevel::Ok
                     : DiagLevel::Warn,
                 text,
                 {{"steps", static_cast<double>(c.steps)},
                  {"stops", static_cast<double>(c.stops)},
                  {"rejected_odom", static_cast<double>(c.rejected_odom + bad_odom_)},
                  {"rejected_manual", static_cast<double>(c.rejected_manual + bad_manual_)},
                  {"rejected_reference", static_cast<double>(c.rejected_reference)},
                  {"saturated", static_cast<double>(c.saturated)},
                  {"pitch_clamped", static_cast<double>(core_->shaper().pitch_clamped())},
                  {"track_err_mean", err_n_ ? err_sum_ / static_cast<double>(err_n_) : 0.0},
                  {"track_err_max", err_max_},
                  {"coverage", coverage_},
                  {"odom_age", core_->safety().odom_age(now())},
                  {"odom_implausible", static_cast<double>(core_->safety().implausible_events())}});
  }

  Context* ctx_{nullptr};
  DriveConfig cfg_;
  double rate_{100.0};
  std::string pose_source_{"odom"}, coverage_source_{"auto"}, odometry_component_{"odometry"};
  std::vector<std::string> watch_{"odometry", "lidar_ingest"};
  GroundCoverageConfig coverage_cfg_;
  std::unique_ptr<DriveController> core_;
  Publisher<peral::msg::WheelCommand> wheels_pub_;
  Publisher<peral::msg::ExcitationState> exc_pub_;
  std::optional<NearGroundCells> cells_;  ///< from the latest good map/octomap
  Pose2 pose_;
  double coverage_{-1.0};
  double err_sum_{0.0}, err_max_{0.0};
  std::uint64_t err_n_{0}, bad_odom_{0}, bad_manual_{0}, bad_map_{0};
  StopReason last_stop_{StopReason::None};
  DriveMode last_mode_{DriveMode::Stop};
  bool last_finished_{false};
};

}  // namespace peral::controller

PERAL_REGISTER_COMPONENT(
    peral::controller::ControllerComponent, "controller",
    "100 Hz tracking PID + oscillation shaping -> drive/wheels, with watchdog and manual override")
