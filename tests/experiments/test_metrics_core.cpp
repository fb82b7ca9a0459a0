// Metrics core against analytic cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "peral/metrics/ate.hpp"
#include "peral/metrics/detection.hpp"
#include "peral/metrics/energy.hpp"
#include "peral/metrics/run_csv.hpp"
#include "peral/metrics/run_metrics.hpp"
#include "peral/metrics/run_verdict.hpp"
#include "peral/metrics/tracking_error.hpp"
#include "peral/metrics/tum_writer.hpp"

using namespace peral::metrics;

namespace {

// Unit circle traversed at 1 rad/s, sampled every 10 ms.
ReferencePath circle_ref(double start, double duration) {
  std::vector<RefPoint> pts;
  for (double t = 0; t <= duration + 1e-9; t += 0.01)
    pts.push_back({t, std::cos(t), std::sin(t), t + M_PI / 2});
  return ReferencePath(start, pts);
}

Trajectory line(double t0, double t1, double dt, const Eigen::Vector3d& offset) {
  Trajectory tr;
  for (double t = t0; t <= t1 + 1e-9; t += dt) {
    PoseSample s;
    s.t = t;
    s.p = Eigen::Vector3d(t, 0.5 * std::sin(t), 0.0) + offset;
    tr.push_back(s);
  }
  return tr;
}

}  // namespace

TEST(TrackingError, RadialOffsetGivesConstantError) {
  const auto ref = circle_ref(2.0, 6.0);
  TrackingError te;
  for (double t = 0; t < 10; t += 0.05) {
    const double tau = t - 2.0;
    // Robot on a circle of radius 1.2 in phase with the reference: error 0.2 everywhere.
    te.add(ref, t, Eigen::Vector3d(1.2 * std::cos(tau), 1.2 * std::sin(tau), 0.3));
  }
  const auto r = te.result();
  ASSERT_TRUE(r.valid());
  EXPECT_NEAR(r.mean, 0.2, 1e-3);
  EXPECT_NEAR(r.max, 0.2, 1e-3);
  // Only samples inside the reference's time span [2, 8] s count.
  EXPECT_NEAR(static_cast<double>(r.samples), 6.0 / 0.05, 2.0);
}

TEST(TrackingError, LagGivesChordError) {
  const auto ref = circle_ref(0.0, 6.0);
  TrackingError te;
  const double lag = 0.5;  // rad behind: error = chord 2 sin(lag/2)
  for (double t = 0; t <= 6.0; t += 0.05)
    te.add(ref, t, Eigen::Vector3d(std::cos(t - lag), std::sin(t - lag), 0));
  EXPECT_NEAR(te.result().mean, 2 * std::sin(lag / 2), 1e-3);
}

TEST(TrackingError, NoReferenceNoSamples) {
  TrackingError te;
  EXPECT_FALSE(te.add(ReferencePath{}, 1.0, Eigen::Vector3d::Zero()).has_value());
  EXPECT_FALSE(te.result().valid());
}

TEST(Ate, KnownOffsetWithoutAlignment) {
  const auto truth = line(0, 10, 0.01, Eigen::Vector3d::Zero());
  const auto est = line(0.005, 9.9, 0.1, Eigen::Vector3d(0.3, -0.4, 0.0));  // |offset| = 0.5
  const auto r = compute_ate(est, truth, AteAlign::None);
  ASSERT_TRUE(r.valid());
  EXPECT_NEAR(r.rmse, 0.5, 2e-3);
  EXPECT_NEAR(r.max, 0.5, 2e-3);
  EXPECT_NEAR(r.final_error, 0.5, 2e-3);
  EXPECT_GT(r.path_length, 9.5);
  EXPECT_NEAR(r.drift_pct, 100 * r.final_error / r.path_length, 1e-9);
}

TEST(Ate, Se3AlignmentRemovesRigidOffset) {
  const auto truth = line(0, 10, 0.01, Eigen::Vector3d::Zero());
  auto est = line(0, 10, 0.1, Eigen::Vector3d::Zero());
  const Eigen::AngleAxisd rot(0.2, Eigen::Vector3d::UnitZ());
  for (auto& s : est) s.p = rot * s.p + Eigen::Vector3d(1.0, 2.0, 0.5);
  EXPECT_GT(compute_ate(est, truth, AteAlign::None).rmse, 0.5);
  EXPECT_LT(compute_ate(est, truth, AteAlign::Se3).rmse, 2e-3);
}

TEST(Ate, EstimatesOutsideTruthAreIgnored) {
  const auto truth = line(0, 5, 0.01, Eigen::Vector3d::Zero());
  const auto est = line(6, 8, 0.1, Eigen::Vector3d::Zero());
  EXPECT_FALSE(compute_ate(est, truth).valid());
}

TEST(Tum, RoundTrip) {
  auto tr = line(0, 1, 0.25, Eigen::Vector3d(1, 2, 3));
  tr[1].q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()));
  Trajectory back;
  std::string why;
  ASSERT_TRUE(parse_tum(to_tum(tr), back, &why)) << why;
  ASSERT_EQ(back.size(), tr.size());
  EXPECT_NEAR(back[1].p.y(), tr[1].p.y(), 1e-6);
  EXPECT_NEAR(back[1].q.angularDistance(tr[1].q), 0.0, 1e-6);
  EXPECT_FALSE(parse_tum("0 1 2\n", back, &why));
  EXPECT_NE(why.find("line 1"), std::string::npos);
}

TEST(Energy, TrapezoidOfLinearRamp) {
  EnergyIntegral e;
  for (int i = 0; i <= 100; ++i) e.add(i * 0.1, 2.0 * i * 0.1);  // P = 2t over 10 s -> 100 J
  EXPECT_NEAR(e.energy_j(), 100.0, 1e-9);
  EXPECT_NEAR(e.mean_power_w(), 10.0, 1e-9);
  e.add(5.0, 1000.0);  // out of order: ignored
  e.add(11.0, std::nan(""));
  EXPECT_EQ(e.rejected(), 2u);
  EXPECT_NEAR(e.energy_j(), 100.0, 1e-9);
}

TEST(Detection, FirstConfirmedMatchWithinRadius) {
  DetectionConfig cfg;
  cfg.truth = {3, 4, 0.15};
  cfg.radius = 0.5;
  DetectionTracker d(cfg);
  d.add(1.0, {{{3.1, 4.0, 0.1}, false}});  // not confirmed yet
  d.add(2.0, {{{9, 9, 0}, true}});         // far away: a false positive
  EXPECT_FALSE(d.result().detected);
  EXPECT_EQ(d.result().false_positives, 1u);
  d.add(3.5, {{{3.3, 4.0, 0.2}, true}, {{9, 9, 0}, true}});
  d.add(5.0, {{{3.1, 4.0, 0.2}, true}});
  ASSERT_TRUE(d.result().detected);
  EXPECT_DOUBLE_EQ(d.result().time_to_detect_s, 3.5);
  EXPECT_NEAR(d.result().error_m, 0.1, 1e-9);
}

TEST(RunMetrics, YamlRoundTrip) {
  RunMetrics m;
  m.status = "failed";
  m.reason = "component odo failed: boom";
  m.completeness = 0.875;
  m.target_detected = 1;
  m.counters["odom_samples"] = 42;
  RunMetrics back;
  std::string why;
  ASSERT_TRUE(from_yaml(to_yaml(m), back, &why)) << why;
  EXPECT_EQ(back.status, "failed");
  EXPECT_EQ(back.reason, m.reason);
  EXPECT_DOUBLE_EQ(back.completeness, 0.875);
  EXPECT_EQ(back.target_detected, 1);
  EXPECT_DOUBLE_EQ(back.counters["odom_samples"], 42);
  EXPECT_FALSE(from_yaml("[1, 2", back, &why));
}

namespace {
peral::metrics::VerdictEvidence healthy_run() {
  peral::metrics::VerdictEvidence ev;
  ev.truth_samples = 1200;
  ev.odom_samples = 600;
  ev.ate_rmse_m = 0.05;
  ev.unit_pitch_max_rad = 0.3;
  return ev;
}
}  // namespace

TEST(RunVerdict, HealthyRunIsOk) {
  const auto v = peral::metrics::judge_run({}, healthy_run());
  EXPECT_TRUE(v.ok()) << v.reason;
  EXPECT_TRUE(v.reason.empty());
}

TEST(RunVerdict, FlippedDriveUnitFailsAsRolledBack) {
  auto ev = healthy_run();
  ev.unit_pitch_max_rad = 1.7;  // past horizontal
  ev.tracking_beyond_s = 5.0;   // the roll-back that follows is explained by the flip
  const auto v = peral::metrics::judge_run({}, ev);
  EXPECT_EQ(v.status, "failed");
  EXPECT_NE(v.reason.find("flipped"), std::string::npos) << v.reason;
}

TEST(RunVerdict, LostPathFailsOnlyWhenHeldLongEnough) {
  auto ev = healthy_run();
  ev.tracking_beyond_s = 1.9;
  EXPECT_TRUE(peral::metrics::judge_run({}, ev).ok());
  ev.tracking_beyond_s = 2.5;
  ev.tracking_beyond_at_s = 31.0;
  const auto v = peral::metrics::judge_run({}, ev);
  EXPECT_EQ(v.status, "failed");
  EXPECT_NE(v.reason.find("lost its path"), std::string::npos) << v.reason;
  EXPECT_NE(v.reason.find("t = 31.0"), std::string::npos) << v.reason;
}

TEST(RunVerdict, MostSpecificReasonFirst) {
  auto ev = healthy_run();
  ev.unit_pitch_max_rad = 2.0;
  ev.ate_rmse_m = 3.0;
  EXPECT_NE(peral::metrics::judge_run({}, ev).reason.find("ATE 3.00"), std::string::npos);
  ev.first_error = "component odometry: boom";
  EXPECT_EQ(peral::metrics::judge_run({}, ev).reason, "component odometry: boom");
  peral::metrics::VerdictConfig lenient;
  lenient.fail_on_component_error = false;
  EXPECT_NE(peral::metrics::judge_run(lenient, ev).reason.find("ATE"), std::string::npos);
}

TEST(ExceedanceTimer, LongestContinuousStretchAboveThreshold) {
  peral::metrics::ExceedanceTimer timer(1.0);
  const double err[] = {0.2, 1.5, 1.6, 0.5, 1.2, 1.3, 1.4, 1.5, std::nan(""), 2.0};
  for (int i = 0; i < 10; ++i) timer.add(0.5 * i, err[i]);
  EXPECT_DOUBLE_EQ(timer.longest_s(), 1.5);        // t = 2.0 .. 3.5
  EXPECT_DOUBLE_EQ(timer.longest_start_s(), 2.0);  // NaN (no reference) ended the last stretch
}

TEST(RunCsv, TimeseriesRowsHaveOneCellPerHeaderColumnAndEmptyCellsForMissingValues) {
  TimeseriesCsv csv;
  TimeseriesRow r;
  r.t_s = 1.23456, r.truth_x_m = 1.0, r.speed_mps = 0.5;
  csv.add(r);  // no odometry, reference or map yet
  r.est_x_m = r.est_y_m = r.est_z_m = 0.25, r.completeness = 0.5;
  csv.add(r);
  const std::string text = csv.text();
  std::vector<std::string> lines;
  for (std::size_t a = 0, b; (b = text.find('\n', a)) != std::string::npos; a = b + 1)
    lines.push_back(text.substr(a, b - a));
  ASSERT_EQ(lines.size(), 3u);
  const auto cells = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
  EXPECT_EQ(cells(lines[1]), cells(lines[0]));
  EXPECT_EQ(cells(lines[2]), cells(lines[0]));
  EXPECT_EQ(lines[1].rfind("1.235,1.000000,0.000000,0.000000,,,,,,,,", 0), 0u) << lines[1];
  EXPECT_NE(lines[2].find(",0.250000,0.250000,0.250000,"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find(",0.50000,,"), std::string::npos) << lines[2];  // near-ground missing
}
