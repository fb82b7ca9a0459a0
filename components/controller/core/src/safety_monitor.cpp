#include "peral/controller/safety_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace peral::controller {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::None:
      return "none";
    case StopReason::NoOdometry:
      return "no odometry yet";
    case StopReason::OdometryStale:
      return "odometry stale";
    case StopReason::OdometryDegraded:
      return "odometry degraded";
    case StopReason::UpstreamFailed:
      return "upstream component failed";
    case StopReason::OdometryImplausible:
      return "odometry implausible (jump beyond the platform's limits)";
  }
  return "?";
}

void SafetyMonitor::odometry(double t, double var) {
  has_odom_ = true;
  last_odom_ = t;
  cov_degraded_ = !std::isfinite(var) || var > cfg_.max_position_var;
  // Degraded odometry restarts the healthy interval the watchdog waits for.
  if (cov_degraded_ || odom_diag_degraded_) healthy_since_ = t;
}

bool SafetyMonitor::plausibility(double t_rx, const OdomSample& s) {
  bool ok = true;
  char why[160] = "";
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.z) ||
      !std::isfinite(s.speed)) {
    ok = false;
    std::snprintf(why, sizeof why, "non-finite pose or twist");
  } else if (s.speed > cfg_.max_speed) {
    ok = false;
    std::snprintf(why, sizeof why, "reported speed %.2f m/s > %.2f m/s", s.speed, cfg_.max_speed);
  } else if (has_sample_) {
    // Interval by the stamps; by the receive clock when the stamps do not move forward sanely.
    double dt = s.stamp - last_.stamp;
    if (!(dt > 0 && dt < 2.0)) dt = std::max(0.0, t_rx - last_rx_);
    const double dp =
        std::sqrt((s.x - last_.x) * (s.x - last_.x) + (s.y - last_.y) * (s.y - last_.y) +
                  (s.z - last_.z) * (s.z - last_.z));
    const double dot =
        std::abs(s.qw * last_.qw + s.qx * last_.qx + s.qy * last_.qy + s.qz * last_.qz) /
        std::sqrt((s.qw * s.qw + s.qx * s.qx + s.qy * s.qy + s.qz * s.qz) *
                  (last_.qw * last_.qw + last_.qx * last_.qx + last_.qy * last_.qy +
                   last_.qz * last_.qz));
    const double dang = 2.0 * std::acos(std::min(1.0, dot));
    if (dp > cfg_.max_speed * dt + cfg_.position_slack) {
      ok = false;
      std::snprintf(why, sizeof why, "position jumped %.2f m in %.3f s", dp, dt);
    } else if (dang > cfg_.max_rate * dt + cfg_.attitude_slack) {
      ok = false;
      std::snprintf(why, sizeof why, "attitude jumped %.1f deg in %.3f s", dang * 180.0 / M_PI, dt);
    }
  }
  has_sample_ = true;
  last_ = s;
  last_rx_ = t_rx;
  if (!ok) {
    if (!implausible_) ++implausible_events_;
    implausible_ = true;
    implausible_why_ = why;
    healthy_since_ = t_rx;
  }
  return ok;
}

void SafetyMonitor::diagnostics(const std::string& component, bool error) {
  failed_[component] = error;
}

std::string SafetyMonitor::failed_component() const {
  for (const auto& [name, failed] : failed_)
    if (failed) return name;
  return {};
}

StopReason SafetyMonitor::check(double now) const {
  if (!failed_component().empty()) return StopReason::UpstreamFailed;
  if (!has_odom_) return StopReason::NoOdometry;
  // "> timeout" with a tiny slack so a sample exactly timeout old still counts as fresh.
  if (!(now - last_odom_ <= cfg_.odom_timeout + 1e-9)) return StopReason::OdometryStale;
  if (cov_degraded_ || odom_diag_degraded_) return StopReason::OdometryDegraded;
  // Latched by an implausible sample; released by healthy_for of plausible, valid odometry
  // (check() runs at the control rate, so the release is measured against now).
  if (implausible_ && now - healthy_since_ < cfg_.healthy_for)
    return StopReason::OdometryImplausible;
  return StopReason::None;
}

}  // namespace peral::controller
