// metrics: records one run (truth, odometry, reference, map stats, targets, excitation) and on
// stop() writes its result files atomically into out_dir: metrics.yaml, traj_estimate.tum,
// traj_truth.tum, timeseries.csv, completeness.csv, reference.csv. Reads sim/ground_truth, so it
// belongs in experiments only, never in the stack under test.
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/metrics/ate.hpp"
#include "peral/metrics/atomic_file.hpp"
#include "peral/metrics/completeness_series.hpp"
#include "peral/metrics/detection.hpp"
#include "peral/metrics/energy.hpp"
#include "peral/metrics/false_targets.hpp"
#include "peral/metrics/run_csv.hpp"
#include "peral/metrics/run_metrics.hpp"
#include "peral/metrics/run_verdict.hpp"
#include "peral/metrics/tracking_error.hpp"
#include "peral/metrics/tum_writer.hpp"
#include "peral/msgs.hpp"

namespace peral::metrics {
namespace {

struct MetricsConfig {
  std::string out_dir;  ///< directory for the result files (created)
  std::vector<double>
      target;  ///< [m] true ground target x,y[,z], or several as x,y,z,x,y,z...; empty = none
  double detection_radius{0.75};   ///< [m] planar match radius for the target
  double sample_rate{20.0};        ///< [Hz] time-series rows
  std::string ate_align{"none"};   ///< none | se3
  metrics::VerdictConfig verdict;  ///< when a run counts as failed (run_verdict.hpp)
};

double pitch_of(const Eigen::Quaterniond& q) {
  // Pitch of the body x axis above the horizontal, positive nose-down (ROS convention: +y
  // rotation).
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(-x.z(), std::hypot(x.x(), x.y()));
}

}  // namespace

class MetricsComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.required_param("out_dir", cfg_.out_dir, "Directory for this run's result files");
    ctx.param(
        "target", cfg_.target,
        "True ground target [x, y(, z)], or several [x, y, z, x, y, z, ...]; empty = no target",
        "m");
    ctx.param("detection_radius", cfg_.detection_radius, "Planar radius for matching a detection",
              "m");
    ctx.param("sample_rate", cfg_.sample_rate, "Time-series sample rate", "Hz");
    ctx.choice_param("ate_align", cfg_.ate_align, {"none", "se3"}, "Alignment before ATE");
    auto& v = cfg_.verdict;
    ctx.param("divergence_ate_m", v.divergence_ate_m, "ATE above which odometry counts as diverged",
              "m");
    ctx.param(
        "divergence_tracking_m", v.divergence_tracking_m,
        "Tracking error that, held for divergence_hold_s, fails the run (robot lost its path)",
        "m");
    ctx.param("divergence_hold_s", v.divergence_hold_s,
              "How long the tracking error must stay beyond divergence_tracking_m", "s");
    ctx.param("flip_pitch_rad", v.flip_pitch_rad,
              "|Unit pitch| beyond which the drive unit has flipped over", "rad");
    ctx.param("fail_on_component_error", v.fail_on_component_error,
              "A component ERROR fails the run");
    ctx.param("require_odometry", v.require_odometry, "Fail the run when no odom arrives at all");
    const auto nt = cfg_.target.size();
    if (nt != 0 && nt != 2 && nt % 3 != 0)
      ctx.fail_param("target", "expected [x, y], [x, y, z] or several [x, y, z, ...], got " +
                                   std::to_string(nt) + " values");
    if (cfg_.sample_rate <= 0.0) ctx.fail_param("sample_rate", "must be > 0");
    if (!(v.divergence_tracking_m > 0.0)) ctx.fail_param("divergence_tracking_m", "must be > 0");
    if (!(v.divergence_hold_s >= 0.0)) ctx.fail_param("divergence_hold_s", "must be >= 0");
    if (!(v.flip_pitch_rad > 0.0)) ctx.fail_param("flip_pitch_rad", "must be > 0");
    tracking_beyond_ = metrics::ExceedanceTimer(v.divergence_tracking_m);
    std::vector<Eigen::Vector3d> truths;
    if (nt == 2) truths.emplace_back(cfg_.target[0], cfg_.target[1], 0.0);
    for (std::size_t i = 0; nt != 2 && i + 2 < nt; i += 3)
      truths.emplace_back(cfg_.target[i], cfg_.target[i + 1], cfg_.target[i + 2]);
    if (!truths.empty()) {
      metrics::DetectionConfig dc;
      dc.truth = truths.front();  // detection columns: the first target
      dc.radius = cfg_.detection_radius;
      detection_ = metrics::DetectionTracker(dc);
    }
    false_targets_ = metrics::FalseTargetCounter(truths, cfg_.detection_radius);

    ctx.subscribe<msg::GroundTruth>(
        "sim/ground_truth", [this](const auto& m) { on_truth(*m); }, Qos::state(200));
    ctx.subscribe<nav_msgs::msg::Odometry>(
        "odom", [this](const auto& m) { on_odom(*m); }, Qos::state(100));
    ctx.subscribe<msg::Reference>(
        "reference", [this](const auto& m) { on_reference(*m); }, Qos::latched());
    ctx.subscribe<msg::MapStats>(
        "map/stats", [this](const auto& m) { on_stats(*m); }, Qos::state());
    ctx.subscribe<msg::GroundTargets>(
        "targets", [this](const auto& m) { on_targets(*m); }, Qos::state());
    ctx.subscribe<msg::ExcitationState>(
        "controller/excitation", [this](const auto& m) { excitation_amp_ = m->amplitude(); },
        Qos::sensor(50));
    ctx.subscribe<msg::Diagnostics>(
        "diagnostics", [this](const auto& m) { on_diag(*m); }, Qos::state(100));
  }

  void start() override { t0_ = ctx_->now().sec(); }

  void stop() override {
    if (ctx_->dry_run() || stopped_) return;
    stopped_ = true;
    write_results();
  }

 private:
  double rel(const builtin_interfaces::msg::Time& stamp) const {
    return from_msg(stamp).sec() - t0_;
  }

  void on_truth(const msg::GroundTruth& m) {
    const double t = rel(m.header().stamp());
    if (!truth_.empty() && t <= truth_.back().t) return;  // duplicate / out of order
    const Eigen::Isometry3d robot = to_eigen(m.robot());
    const Eigen::Isometry3d lidar = to_eigen(m.lidar());
    // Truth in the odometry convention: shell-centre position, LiDAR attitude.
    truth_.push_back({t, robot.translation(), Eigen::Quaterniond(lidar.rotation())});
    energy_.add(t, m.motor_power());
    // LiDAR height above the local floor: the robot started on flat floor (z = 0), and its
    // centre rises with the ground it rolls on (ramps), so floor z ~ robot z - start robot z.
    lidar_height_sum_ += lidar.translation().z() - (robot.translation().z() - truth_.front().p.z());
    if (std::hypot(m.twist().linear().x(), m.twist().linear().y()) > 0.05) motion_end_ = t;
    const double pitch = m.unit_pitch();
    pitch_sq_ += pitch * pitch;
    pitch_max_ = std::max(pitch_max_, std::abs(pitch));
    ++pitch_n_;
    const auto err = tracking_.add(ref_, t, robot.translation());
    tracking_beyond_.add(t, err ? *err : std::nan(""));
    if (t + 1e-9 >= next_row_t_) {
      next_row_t_ = t + 1.0 / cfg_.sample_rate;
      add_row(t, robot.translation(), m, err, pitch_of(Eigen::Quaterniond(lidar.rotation())));
    }
  }

  void add_row(double t, const Eigen::Vector3d& p, const msg::GroundTruth& m,
               std::optional<double> err, double lidar_pitch) {
    const double nan = std::nan("");
    const auto x = ref_.at(t);
    const auto last = completeness_.last();
    metrics::TimeseriesRow r;
    r.t_s = t;
    r.truth_x_m = p.x(), r.truth_y_m = p.y(), r.truth_z_m = p.z();
    if (!est_.empty())
      r.est_x_m = est_.back().p.x(), r.est_y_m = est_.back().p.y(), r.est_z_m = est_.back().p.z();
    if (x) r.ref_x_m = x->x(), r.ref_y_m = x->y();
    r.tracking_error_m = err ? *err : nan;
    r.progress = ref_.empty() ? nan : ref_.progress(t);
    r.unit_pitch_deg = m.unit_pitch() * 180.0 / M_PI;
    r.unit_roll_deg = m.unit_roll() * 180.0 / M_PI;
    r.lidar_pitch_deg = lidar_pitch * 180.0 / M_PI;
    r.motor_power_w = m.motor_power();
    r.speed_mps = m.twist().linear().x();
    r.completeness = last.total >= 0 ? last.total : nan;
    r.completeness_near_ground = last.near_ground >= 0 ? last.near_ground : nan;
    r.excitation_amplitude = excitation_amp_;
    timeseries_.add(r);
  }

  void on_odom(const nav_msgs::msg::Odometry& m) {
    const double t = rel(m.header().stamp());
    const Eigen::Isometry3d T = to_eigen(m.pose().pose());
    if (!T.matrix().allFinite()) {
      ++odom_nonfinite_;
      return;
    }
    if (!est_.empty() && t <= est_.back().t) return;
    est_.push_back({t, T.translation(), Eigen::Quaterniond(T.rotation())});
  }

  void on_reference(const msg::Reference& m) {
    std::vector<metrics::RefPoint> pts;
    pts.reserve(m.samples().size());
    for (const auto& s : m.samples()) pts.push_back({s.t(), s.x(), s.y(), s.yaw()});
    ref_ = metrics::ReferencePath(rel(m.header().stamp()), std::move(pts));
    ref_name_ = m.name();
  }

  void on_stats(const msg::MapStats& m) {
    completeness_.add({rel(m.header().stamp()), m.completeness(), m.completeness_near_ground(),
                       m.occupied_voxels()});
  }

  void on_targets(const msg::GroundTargets& m) {
    std::vector<metrics::TargetObservation> obs;
    for (const auto& t : m.targets())
      obs.push_back(
          {{t.position().x(), t.position().y(), t.position().z()}, t.confirmed(), t.id()});
    detection_.add(ctx_->now().sec() - t0_, obs);
    false_targets_.add(obs);
    ++targets_msgs_;
  }

  void on_diag(const msg::Diagnostics& m) {
    if (m.level() == msg::Diagnostics_Constants::ERROR && first_error_.empty())
      first_error_ = "component " + m.component() + ": " + m.text();
  }

  void write_results() {
    metrics::RunMetrics r;
    r.duration_s = ctx_->now().sec() - t0_;
    const auto c = completeness_.last();
    r.completeness = c.total;
    r.completeness_near_ground = c.near_ground;
    const auto te = tracking_.result();
    if (te.valid()) {
      r.tracking_error_mean_m = te.mean;
      r.tracking_error_max_m = te.max;
    }
    const auto ate = metrics::compute_ate(
        est_, truth_, cfg_.ate_align == "se3" ? metrics::AteAlign::Se3 : metrics::AteAlign::None);
    if (ate.valid()) {
      r.ate_rmse_m = ate.rmse;
      r.drift_pct = ate.drift_pct;
    }
    if (truth_.size() > 1) r.energy_j = energy_.energy_j();
    if (!cfg_.target.empty()) {
      const auto& d = detection_.result();
      r.target_detected = d.detected ? 1 : 0;
      r.target_error_m = d.error_m;
      r.time_to_detect_s = d.time_to_detect_s;
    }
    r.path_length_m = metrics::path_length(truth_);
    if (!truth_.empty()) r.lidar_height_m = lidar_height_sum_ / static_cast<double>(truth_.size());
    r.motion_end_s = motion_end_;
    if (false_targets_.seen_any()) r.false_targets = static_cast<int>(false_targets_.count());
    for (const auto& s : truth_)
      r.reached_height_m = std::max(r.reached_height_m, s.p.z() - truth_.front().p.z());
    if (pitch_n_ > 0) {
      r.lidar_pitch_rms_deg = std::sqrt(pitch_sq_ / static_cast<double>(pitch_n_)) * 180.0 / M_PI;
      r.lidar_pitch_max_deg = pitch_max_ * 180.0 / M_PI;
    }
    r.counters = {{"truth_samples", double(truth_.size())},
                  {"odom_samples", double(est_.size())},
                  {"odom_nonfinite", double(odom_nonfinite_)},
                  {"map_stats", double(completeness_.samples().size())},
                  {"targets_msgs", double(targets_msgs_)},
                  {"tracking_samples", double(te.samples)},
                  {"reference_samples", double(ref_.samples().size())}};
    metrics::VerdictEvidence ev;
    ev.first_error = first_error_;
    ev.odom_nonfinite = odom_nonfinite_;
    if (ate.valid()) ev.ate_rmse_m = ate.rmse;
    ev.odom_samples = est_.size();
    ev.truth_samples = truth_.size();
    ev.unit_pitch_max_rad = pitch_max_;
    ev.tracking_beyond_s = tracking_beyond_.longest_s();
    ev.tracking_beyond_at_s = tracking_beyond_.longest_start_s();
    const auto verdict = metrics::judge_run(cfg_.verdict, ev);
    r.status = verdict.status;
    r.reason = verdict.reason;

    ::mkdir(cfg_.out_dir.c_str(), 0755);
    const std::string d = cfg_.out_dir + "/";
    std::string why;
    bool ok = metrics::write_tum(d + "traj_estimate.tum", est_, &why) &&
              metrics::write_tum(d + "traj_truth.tum", truth_, &why) &&
              metrics::write_file_atomic(d + "timeseries.csv", timeseries_.text(), &why) &&
              metrics::write_file_atomic(d + "completeness.csv",
                                         metrics::completeness_csv(completeness_), &why) &&
              metrics::write_file_atomic(d + "reference.csv", metrics::reference_csv(ref_), &why) &&
              metrics::write_file_atomic(d + "metrics.yaml", metrics::to_yaml(r),
                                         &why);  // last: marks "complete"
    if (!ok)
      ctx_->log().error("metrics: {}", why);
    else
      ctx_->log().info("metrics: wrote {} (status {})", d + "metrics.yaml", r.status);
  }

  Context* ctx_{nullptr};
  MetricsConfig cfg_;
  double t0_{0.0};
  bool stopped_{false};
  metrics::Trajectory truth_, est_;
  metrics::ReferencePath ref_;
  std::string ref_name_;
  metrics::TrackingError tracking_;
  metrics::ExceedanceTimer tracking_beyond_;
  metrics::EnergyIntegral energy_;
  metrics::DetectionTracker detection_;
  metrics::FalseTargetCounter false_targets_{{}, 0.75};
  double lidar_height_sum_{0.0}, motion_end_{-1.0};
  metrics::CompletenessSeries completeness_;
  double excitation_amp_{std::nan("")};
  double pitch_sq_{0.0}, pitch_max_{0.0};
  std::size_t pitch_n_{0}, odom_nonfinite_{0}, targets_msgs_{0};
  double next_row_t_{-1e9};
  metrics::TimeseriesCsv timeseries_;
  std::string first_error_;
};

}  // namespace peral::metrics

PERAL_REGISTER_COMPONENT(peral::metrics::MetricsComponent, "metrics",
                         "Experiment metrics: records a run, writes result files")
