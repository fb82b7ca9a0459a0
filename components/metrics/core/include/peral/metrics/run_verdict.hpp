#pragma once
// The run verdict: whether a run counts, and why not. Decided from what the metrics component
// observed, most specific reason first, so runs.csv's `reason` names the first thing that broke.
#include <cstddef>
#include <string>

namespace peral::metrics {

struct VerdictConfig {
  double divergence_ate_m{2.0};  ///< [m] odometry ATE above this = odometry diverged
  // A robot that stays this far from its reference for this long is no longer tracking it: the
  // mecanum base stalled on a ramp beyond its traction limit, a sphere that rolled back. 1 m is
  // ~6x the worst tracking error the paper reports (0.172 m), so a working run never reaches it.
  double divergence_tracking_m{1.0};  ///< [m]
  double divergence_hold_s{2.0};      ///< [s] continuous time beyond divergence_tracking_m
  // The drive unit swinging past horizontal (|unit pitch| > 90 deg) has flipped over inside the
  // shell: it no longer drives the sphere, which rolls back (components/sim/PLATFORMS.md).
  double flip_pitch_rad{1.5707963267948966};  ///< [rad]
  bool fail_on_component_error{true};         ///< a component reporting ERROR fails the run
  bool require_odometry{false};               ///< no odom at all fails the run
};

/// Evidence gathered over a run; every field defaults to "nothing went wrong".
struct VerdictEvidence {
  std::string first_error;        ///< first component ERROR ("" = none)
  std::size_t odom_nonfinite{0};  ///< odometry samples with NaN/Inf poses
  double ate_rmse_m{-1.0};        ///< [m] -1 = not computed
  std::size_t odom_samples{0};
  std::size_t truth_samples{0};
  double unit_pitch_max_rad{0.0};  ///< [rad] largest |unit pitch| seen
  double tracking_beyond_s{0.0};   ///< [s] longest continuous stretch beyond divergence_tracking_m
  double tracking_beyond_at_s{-1.0};  ///< [s] run time that stretch began, -1 = never
};

struct Verdict {
  std::string status{"ok"};  ///< ok | failed
  std::string reason;        ///< empty when ok
  bool ok() const { return status == "ok"; }
};

Verdict judge_run(const VerdictConfig& cfg, const VerdictEvidence& ev);

/// Longest continuous time a sampled signal stays above a threshold (tracking error over time).
class ExceedanceTimer {
 public:
  explicit ExceedanceTimer(double threshold = 1.0) : threshold_(threshold) {}
  void add(double t, double value);
  double longest_s() const { return longest_; }
  double longest_start_s() const { return longest_start_; }

 private:
  double threshold_;
  double start_{-1.0};
  double longest_{0.0};
  double longest_start_{-1.0};
};

}  // namespace peral::metrics
