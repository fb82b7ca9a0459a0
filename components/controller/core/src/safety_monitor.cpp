#include "peral/controller/safety_monitor.hpp"

#include <cmath>

namespace peral::controller {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::None: return "none";
    case StopReason::NoOdometry: return "no odometry yet";
    case StopReason::OdometryStale: return "odometry stale";
    case StopReason::OdometryDegraded: return "odometry degraded";
    case StopReason::UpstreamFailed: return "upstream component failed";
  }
  return "?";
}

void SafetyMonitor::odometry(double t, double var) {
  has_odom_ = true;
  last_odom_ = t;
  cov_degraded_ = !std::isfinite(var) || var > cfg_.max_position_var;
}

void SafetyMonitor::diagnostics(const std::string& component, bool error) { failed_[component] = error; }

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
  return StopReason::None;
}

}  // namespace peral::controller
