#pragma once
// Safety monitor: decides whether the wheels may turn. Stale or degraded odometry and failed
// upstream components stop the drive; the reason is reported.
#include <map>
#include <string>

namespace peral::controller {

enum class StopReason : int { None = 0, NoOdometry, OdometryStale, OdometryDegraded, UpstreamFailed };
const char* to_string(StopReason r);

struct SafetyConfig {
  double odom_timeout{0.3};        ///< odometry older than this stops the drive [s]
  double max_position_var{0.25};   ///< odometry position variance above this = degraded [m^2]
};

class SafetyMonitor {
 public:
  explicit SafetyMonitor(SafetyConfig cfg = {}) : cfg_(cfg) {}
  /// A valid odometry sample arrived at `t` [s] with position variance `var` [m^2].
  void odometry(double t, double var);
  /// Diagnostics of `component`: error = level ERROR.
  void diagnostics(const std::string& component, bool error);
  /// The odometry component itself reports degraded (ERROR diagnostics).
  void set_odometry_degraded(bool d) { odom_diag_degraded_ = d; }
  StopReason check(double now) const;
  /// Name of a failed upstream component (first), empty if none.
  std::string failed_component() const;
  double odom_age(double now) const { return has_odom_ ? now - last_odom_ : -1.0; }

 private:
  SafetyConfig cfg_;
  bool has_odom_{false};
  double last_odom_{0.0};
  bool cov_degraded_{false};
  bool odom_diag_degraded_{false};
  std::map<std::string, bool> failed_;
};

}  // namespace peral::controller
