#pragma once
// Safety monitor: decides whether the wheels may turn. Stale or degraded odometry and failed
// upstream components stop the drive; the reason is reported. A pose-plausibility watchdog
// also stops it when the odometry jumps in position or attitude, or reports a speed, beyond
// what the platform can do, and lets it resume only after `healthy_for` seconds of plausible,
// valid odometry.
#include <map>
#include <string>

namespace peral::controller {

enum class StopReason : int {
  None = 0,
  NoOdometry,
  OdometryStale,
  OdometryDegraded,
  UpstreamFailed,
  OdometryImplausible
};
const char* to_string(StopReason r);

struct SafetyConfig {
  double odom_timeout{0.3};       ///< odometry older than this stops the drive [s]
  double max_position_var{0.25};  ///< odometry position variance above this = degraded [m^2]
  // Plausibility (sphere: max_v 0.6 m/s, pendulum swing ~2 Hz x +-15 deg -> ~2 rad/s; margins
  // 2-3x).
  double max_speed{1.5};        ///< [m/s] faster position change or reported speed = implausible
  double max_rate{6.0};         ///< [rad/s] faster attitude change = implausible
  double position_slack{0.05};  ///< [m] allowed on top of max_speed * dt (noise, stamp jitter)
  double attitude_slack{0.05};  ///< [rad] allowed on top of max_rate * dt
  double healthy_for{1.0};      ///< [s] of plausible, valid odometry before the wheels resume
};

/// One odometry sample as the watchdog sees it.
struct OdomSample {
  double stamp{0};                    ///< [s] message stamp
  double x{0}, y{0}, z{0};            ///< [m]
  double qw{1}, qx{0}, qy{0}, qz{0};  ///< attitude
  double speed{0};                    ///< [m/s] reported linear speed (norm of the twist)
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
  /// Pose-plausibility check of a sample received at `t_rx` [s]; returns false if implausible.
  bool plausibility(double t_rx, const OdomSample& s);
  /// Why the last implausible sample was rejected (empty if none yet).
  const std::string& implausible_reason() const { return implausible_why_; }
  long implausible_events() const { return implausible_events_; }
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
  bool has_sample_{false};
  OdomSample last_{};
  double last_rx_{0};
  bool implausible_{false};  ///< latched until healthy_for of good samples
  double healthy_since_{0};
  std::string implausible_why_;
  long implausible_events_{0};
};

}  // namespace peral::controller
