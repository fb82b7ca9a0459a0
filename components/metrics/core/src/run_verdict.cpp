#include "peral/metrics/run_verdict.hpp"

#include <cmath>

#include "peral/util/number_format.hpp"

namespace peral::metrics {
namespace {

Verdict failed(std::string why) {
  return {"failed", std::move(why)};
}

}  // namespace

Verdict judge_run(const VerdictConfig& cfg, const VerdictEvidence& ev) {
  if (cfg.fail_on_component_error && !ev.first_error.empty()) return failed(ev.first_error);
  if (ev.odom_nonfinite > 0) return failed("odometry diverged (non-finite pose)");
  if (ev.ate_rmse_m > cfg.divergence_ate_m)
    return failed("odometry diverged (ATE " + util::fixed(ev.ate_rmse_m, 2) + " m > " +
                  util::fixed(cfg.divergence_ate_m, 2) + " m)");
  if (cfg.require_odometry && ev.odom_samples == 0)
    return failed("no odometry received (odometry never initialised)");
  if (ev.truth_samples == 0) return failed("no ground truth received (is the sim running?)");
  // A flip explains the tracking loss that follows it, so it is reported first.
  if (ev.unit_pitch_max_rad > cfg.flip_pitch_rad)
    return failed("drive unit flipped over (|unit pitch| " +
                  util::fixed(ev.unit_pitch_max_rad * 180.0 / M_PI, 0) + " deg > " +
                  util::fixed(cfg.flip_pitch_rad * 180.0 / M_PI, 0) +
                  " deg): the robot rolled back");
  if (ev.tracking_beyond_s >= cfg.divergence_hold_s)
    return failed("robot lost its path (tracking error > " +
                  util::fixed(cfg.divergence_tracking_m, 2) + " m for " +
                  util::fixed(ev.tracking_beyond_s, 1) +
                  " s from t = " + util::fixed(ev.tracking_beyond_at_s, 1) +
                  " s): stalled, slid back or never reached the goal");
  return {};
}

void ExceedanceTimer::add(double t, double value) {
  if (!(value > threshold_)) {  // NaN (reference undefined) ends a stretch too
    start_ = -1.0;
    return;
  }
  if (start_ < 0.0) start_ = t;
  if (t - start_ > longest_) {
    longest_ = t - start_;
    longest_start_ = start_;
  }
}

}  // namespace peral::metrics
