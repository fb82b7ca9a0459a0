#include "peral/controller/drive_controller.hpp"

#include <algorithm>
#include <cmath>

namespace peral::controller {

DriveController::DriveController(DriveConfig cfg, std::uint64_t seed)
    : cfg_(cfg),
      drive_(cfg.drive),
      tracker_(cfg.tracking),
      pursuit_(cfg.pursuit),
      shaper_(cfg.excitation, seed),
      safety_(cfg.safety) {}

bool DriveController::set_reference(std::vector<RefSample> samples, double start_time,
                                    std::string* why) {
  if (!std::isfinite(start_time) || !track_.load(std::move(samples), why)) {
    ++counters_.rejected_reference;
    return false;
  }
  ref_start_ = start_time;
  tracker_.reset();
  return true;
}

void DriveController::set_plan(const std::vector<Pose2>& path) {
  pursuit_.set_path(path);
}

bool DriveController::odometry(double t_rx, double t_stamp, const Pose2& pose,
                               double position_var) {
  if (!all_finite(t_rx, t_stamp, pose.x, pose.y, pose.yaw) || std::abs(pose.x) > 1e4 ||
      std::abs(pose.y) > 1e4) {
    ++counters_.rejected_odom;
    return false;
  }
  pose_ = pose;
  pose_stamp_ = t_stamp;
  has_pose_ = true;
  safety_.odometry(t_rx, position_var);
  return true;
}

bool DriveController::manual(double t_rx, const Twist2& cmd) {
  if (!all_finite(t_rx, cmd.v, cmd.w) || std::abs(cmd.v) > 100.0 || std::abs(cmd.w) > 1000.0) {
    ++counters_.rejected_manual;
    return false;
  }
  manual_cmd_ = {clampd(cmd.v, -cfg_.max_v, cfg_.max_v), clampd(cmd.w, -cfg_.max_w, cfg_.max_w)};
  manual_t_ = t_rx;
  return true;
}

Pose2 DriveController::current_pose(double now) const {
  if (!cfg_.extrapolate_pose) return pose_;
  // Hold-and-predict: unicycle forward from the odometry stamp with the last command.
  const double dt = clampd(now - pose_stamp_, 0.0, 0.2);
  Pose2 p = pose_;
  const double yaw_mid = p.yaw + 0.5 * last_cmd_.w * dt;
  p.x += last_cmd_.v * dt * std::cos(yaw_mid);
  p.y += last_cmd_.v * dt * std::sin(yaw_mid);
  p.yaw = wrap_angle(p.yaw + last_cmd_.w * dt);
  return p;
}

DriveOutput DriveController::stop_output(StopReason r, DriveMode shown) {
  // Immediate zero (no acceleration ramp): a stop must take effect within one cycle.
  DriveOutput out;
  out.mode = shown;
  out.stop = r;
  tracker_.reset();
  shaper_.reset_motion();
  last_cmd_ = {};
  last_wheels_ = {};
  if (r != StopReason::None) ++counters_.stops;
  return out;
}

DriveOutput DriveController::step(double now) {
  ++counters_.steps;
  double dt = has_step_ ? now - last_step_ : 0.01;
  if (!std::isfinite(dt) || dt <= 0.0) dt = 1e-3;
  dt = std::min(dt, 0.1);
  last_step_ = now;
  has_step_ = true;

  // 1. Safety first; manual may bypass odometry checks when configured (never upstream failure).
  const StopReason safety = safety_.check(now);
  const bool manual_fresh = now - manual_t_ <= cfg_.manual_timeout;
  const bool manual_allowed = safety == StopReason::None || (cfg_.manual_ignores_odometry &&
                                                             safety != StopReason::UpstreamFailed);
  if (safety != StopReason::None && !(manual_fresh && manual_allowed))
    return stop_output(safety, DriveMode::Stop);

  // 2. Nominal command by mode.
  DriveOutput out;
  const Pose2 pose = current_pose(now);
  double curvature = 0.0, err = 0.0;
  if (manual_fresh) {
    out.mode = DriveMode::Manual;
    out.nominal = manual_cmd_;
  } else if (cfg_.mode == DriveMode::Trajectory) {
    out.mode = DriveMode::Trajectory;
    if (track_.empty()) return stop_output(StopReason::None, DriveMode::Trajectory);
    const double t = now - ref_start_;
    out.ref = track_.at(t);
    out.finished = t > track_.duration();
    out.active = t >= 0.0 && !out.finished;
    if (!out.active) {
      DriveOutput s = stop_output(StopReason::None, DriveMode::Trajectory);
      s.finished = out.finished;
      s.ref = out.ref;
      return s;
    }
    out.tracking = tracker_.step(pose, out.ref, dt);
    out.nominal = out.tracking.cmd;
    curvature = track_.curvature(t);
    err = out.tracking.error;
  } else {
    out.mode = DriveMode::Goal;
    const PursuitResult pr = pursuit_.step(pose);
    out.finished = pr.reached;
    out.active = pursuit_.has_path() && !pr.reached;
    out.nominal = pr.cmd;
    curvature = pr.curvature;
    err = pr.cross_error;
  }

  // 3. Oscillation shaping on top of the nominal command (not in manual mode).
  ExcitationInput ein;
  ein.dt = dt;
  ein.nominal_v = out.nominal.v;
  ein.coverage = coverage_;
  ein.tracking_error = err;
  ein.curvature = curvature;
  ein.enabled = out.active;
  out.excitation = shaper_.step(ein);
  out.command = {clampd(out.nominal.v + out.excitation.added_v, -cfg_.max_v, cfg_.max_v),
                 clampd(out.nominal.w + out.excitation.added_w, -cfg_.max_w, cfg_.max_w)};

  // 4. Wheels with saturation and acceleration limits.
  const WheelSpeeds want = drive_.to_wheels(out.command);
  out.wheels = drive_.limit(want, last_wheels_, dt);
  if (out.wheels.left != want.left || out.wheels.right != want.right) ++counters_.saturated;
  last_wheels_ = out.wheels;
  last_cmd_ = drive_.to_twist(out.wheels);
  return out;
}

}  // namespace peral::controller
