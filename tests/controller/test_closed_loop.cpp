// Closed loop in the simulator (sphere, lab): planner + controller + sim, true odometry
// (controller odom remapped to sim/odom). Figure-8 tracking without / with fixed excitation,
// LiDAR pitch range, and a goal across the lab around obstacles.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "harness.hpp"
#include "peral/controller/reference_track.hpp"
#include "peral/convert.hpp"
#include "peral/planner/costmap_builder.hpp"
#include "peral/sim/reference_scan.hpp"
#include "peral/sim/world.hpp"

using peral::testing::Harness;
using namespace peral::controller;

namespace {

struct RunResult {
  double mean_err{0}, max_err{0}, pitch_range{0}, pitch_std{0};
  std::size_t samples{0};
  double duration{0};
};

const char* kSim = "{world: lab, platform: sphere, lidar_enabled: false}";

/// Figure-8 at 0.5 m/s from the lab start pose; error = true position vs x*(t) over the trajectory.
/// full_stack: simulated MID360 + IMU -> lidar_ingest -> odometry -> controller (the real
/// odometry); otherwise the controller reads the simulator's true pose (sim/odom).
RunResult run_figure8(const std::string& controller_params, int laps = 2, std::uint64_t seed = 1,
                      bool full_stack = false) {
  peral::testing::HarnessOptions opt;
  opt.seed = seed;
  Harness h(opt);
  if (full_stack) {
    h.add("sim", "sim", "{world: lab, platform: sphere}");
    h.add("lidar_ingest", "lidar_ingest", "{}");
    // The sphere's MID360 optical centre: 0.047 m above the shell centre, 0.172 m above the floor.
    h.add("odometry", "odometry",
          "{initial_pose: [-2.5, -1.6, 0.172, 0, 0, 0], pivot_in_lidar: [0, 0, -0.047]}");
  } else {
    h.add("sim", "sim", kSim);
  }
  h.add("planner", "planner",
        "{mode: trajectory, shape: figure8, speed: 0.5, accel: 0.2, laps: " + std::to_string(laps) +
            ", origin_x: -2.5, origin_y: -1.6, heading: 0.0, start_delay: " +
            (full_stack ? "2.0" : "1.0") + "}");
  h.add("controller", "controller", controller_params, full_stack ? "{}" : "{odom: sim/odom}");
  auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
  auto& ref = h.record<peral::msg::Reference>("reference", peral::Qos::latched());
  h.start();
  h.run_for(1.0);
  EXPECT_EQ(ref.size(), 1u);
  RunResult r;
  if (ref.empty()) return r;
  std::vector<RefSample> s;
  for (const auto& q : ref[0].msg->samples())
    s.push_back({q.t(), q.x(), q.y(), q.yaw(), q.v(), q.w()});
  ReferenceTrack track;
  EXPECT_TRUE(track.load(s));
  const double t0 = peral::from_msg(ref[0].msg->header().stamp()).sec();
  r.duration = track.duration();
  h.run_for(track.duration() + 1.5);
  double sum = 0, pmin = 1e9, pmax = -1e9, psum = 0, psq = 0;
  const bool trace = std::getenv("PERAL_CTL_TRACE") != nullptr;
  for (const auto& g : gt) {
    const double t = peral::from_msg(g.msg->header().stamp()).sec() - t0;
    if (trace && std::lround(t * 100) % 20 == 0) {
      const RefSample x = track.at(t);
      std::printf(
          "t %6.2f ref %6.3f %6.3f  gt %6.3f %6.3f  v %6.3f w %6.3f pitch %7.4f  wheels %6.2f "
          "%6.2f\n",
          t, x.x, x.y, g.msg->robot().position().x(), g.msg->robot().position().y(),
          g.msg->twist().linear().x(), g.msg->twist().angular().z(), g.msg->unit_pitch(),
          g.msg->wheel_left(), g.msg->wheel_right());
    }
    if (t < 0 || t > track.duration()) continue;
    const RefSample x = track.at(t);
    const double e =
        std::hypot(g.msg->robot().position().x() - x.x, g.msg->robot().position().y() - x.y);
    sum += e;
    r.max_err = std::max(r.max_err, e);
    const double p = g.msg->unit_pitch();
    pmin = std::min(pmin, p), pmax = std::max(pmax, p), psum += p, psq += p * p;
    ++r.samples;
  }
  if (r.samples) {
    const auto n = static_cast<double>(r.samples);
    r.mean_err = sum / n;
    r.pitch_range = pmax - pmin;
    r.pitch_std = std::sqrt(std::max(0.0, psq / n - (psum / n) * (psum / n)));
  }
  std::printf("figure8 %s: mean %.4f m, max %.4f m, pitch range %.4f rad (std %.4f), %zu samples\n",
              controller_params.c_str(), r.mean_err, r.max_err, r.pitch_range, r.pitch_std,
              r.samples);
  return r;
}

}  // namespace

/// Tuning aid: PERAL_CTL_PARAMS="{...}" runs one figure-8 with those controller params.
TEST(ClosedLoopSim, DISABLED_Tune) {
  const char* p = std::getenv("PERAL_CTL_PARAMS");
  const char* seed = std::getenv("PERAL_CTL_SEED");
  run_figure8(p ? p : "{}", 2, seed ? std::stoull(seed) : 1);
}

/// Real odometry: PERAL_CTL_FULL=1 with PERAL_CTL_PARAMS (e.g. pose_source: fast).
TEST(ClosedLoopSim, DISABLED_TuneFullStack) {
  const char* p = std::getenv("PERAL_CTL_PARAMS");
  run_figure8(p ? p : "{}", 1, 1, true);
}

TEST(ClosedLoopSim, Figure8TracksWithinBoundsAndExcitationWidensPitch) {
  const RunResult off = run_figure8("{excitation: off}");
  const RunResult fixed = run_figure8("{excitation: fixed}");
  ASSERT_GT(off.samples, 1000u);
  ASSERT_GT(fixed.samples, 1000u);
  EXPECT_LE(off.mean_err, 0.05);
  EXPECT_LE(fixed.mean_err, 0.06);
  // Off, the sphere already pitches ~0.18 rad peak to peak (k = 0.315 rad per m/s^2, PLATFORMS.md),
  // and the motor deadband's start-up step adds a one-off swing to the range, so the sweep is
  // compared by its standard deviation over the run (drive as built: off 0.038, fixed 0.109 rad).
  EXPECT_GE(fixed.pitch_std, 2.0 * off.pitch_std);
}

/// One lap of `shape` (figure8 | circle | oval) at 0.5 m/s in the open middle of the tactical
/// hall, controller on the true pose and attitude (sim/odom); returns the largest |LiDAR pitch|.
double max_pitch_on(const std::string& shape, const std::string& controller_params,
                    std::uint64_t seed) {
  peral::testing::HarnessOptions opt;
  opt.seed = seed;
  Harness h(opt);
  h.add("sim", "sim",
        "{world: tactical, platform: sphere, lidar_enabled: false, start: [0.0, -1.5, 0.0]}");
  h.add("planner", "planner",
        "{mode: trajectory, shape: " + shape +
            ", speed: 0.5, laps: 1, origin_x: 0.0, origin_y: -1.5, heading: 0.0, "
            "start_delay: 1.0}");
  h.add("controller", "controller", controller_params, "{odom: sim/odom}");
  auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
  auto& ref = h.record<peral::msg::Reference>("reference", peral::Qos::latched());
  h.start();
  h.run_for(1.0);
  if (ref.empty()) return -1;
  ReferenceTrack track;
  std::vector<RefSample> s;
  for (const auto& q : ref[0].msg->samples())
    s.push_back({q.t(), q.x(), q.y(), q.yaw(), q.v(), q.w()});
  EXPECT_TRUE(track.load(s));
  h.run_for(track.duration() + 2.0);
  double worst = 0, t_worst = 0;
  for (const auto& g : gt)
    if (std::abs(g.msg->unit_pitch()) > worst)
      worst = std::abs(g.msg->unit_pitch()), t_worst = g.at.sec();
  if (std::getenv("PERAL_CTL_TRACE"))
    std::printf("worst %.3f rad at t %.2f s of %.2f\n", worst, t_worst, track.duration() + 3.0);
  return worst;
}

TEST(ClosedLoopSim, ExcitationPitchLimitBoundsTheActualLidarPitch) {
  // The bound is on the real (simulated) LiDAR pitch in closed loop, not only on the shaper's own
  // predictor: the predictor is corrected with the measured attitude (odometry; here sim/odom).
  const double limit = 0.26;  // max_pitch default [rad] (14.9 deg)
  for (const std::string shape : {"figure8", "circle", "oval"})
    for (std::uint64_t seed : {1u, 2u}) {
      const double fixed =
          max_pitch_on(shape, "{excitation: fixed, excitation_amplitude: 0.08}", seed);
      if (std::getenv("PERAL_CTL_TRACE"))
        std::printf("%s seed %d: fixed %.3f off %.3f rad\n", shape.c_str(), int(seed), fixed,
                    max_pitch_on(shape, "{excitation: off}", seed));
      EXPECT_GT(fixed, 0.05) << shape << " seed " << seed
                             << ": the excitation must swing the LiDAR";
      EXPECT_LE(fixed, limit) << shape << " seed " << seed << ": " << fixed * 180 / M_PI << " deg";
    }
}

TEST(ClosedLoopSim, Figure8WithRealOdometryBothPoseSources) {
  // The stack under test end to end: simulated MID360 + IMU -> lidar_ingest -> odometry.
  for (const char* type : {"lidar_ingest", "odometry"})
    if (!std::filesystem::exists(std::string(PERAL_PLUGIN_DIR) + "/libperal_component_" + type +
                                 ".so"))
      GTEST_SKIP() << "plugin '" << type << "' is not built (PERAL_AREAS)";
  for (const std::string src : {"odom", "fast"}) {
    const RunResult off = run_figure8("{excitation: off, pose_source: " + src + "}", 2, 1, true);
    const RunResult fixed =
        run_figure8("{excitation: fixed, pose_source: " + src + "}", 2, 1, true);
    ASSERT_GT(off.samples, 1000u);
    EXPECT_LE(off.mean_err, 0.05) << src;
    EXPECT_LE(fixed.mean_err, 0.06) << src;
    // Standard deviation, as above (drive as built: odom 0.036 -> 0.113 rad; fast 0.040 -> 0.074
    // rad, the pitch bound closing on the measured attitude clamps more with pose_source fast).
    EXPECT_GE(fixed.pitch_std, 1.6 * off.pitch_std) << src;
  }
}

/// System identification of the sim's speed -> pitch response (prints; not a check).
TEST(ClosedLoopSim, DISABLED_PitchResponse) {
  for (double f : {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0}) {
    Harness h;
    h.add("sim", "sim", kSim);
    auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
    h.start();
    const double a = 0.02;  // m/s
    for (int i = 0; i < 1000; ++i) {
      const double t = i * 0.01;
      const double v =
          0.3 * std::min(1.0, t / 2.0) + (t > 3 ? a * std::sin(2 * M_PI * f * t) : 0.0);
      peral::msg::WheelCommand w;
      w.left(v / 0.035);
      w.right(v / 0.035);
      w.mode(1);
      h.inject("drive/wheels", w);
      h.run_for(0.01);
    }
    double pmin = 1e9, pmax = -1e9;
    for (const auto& g : gt)
      if (g.at.sec() > 6.0)
        pmin = std::min(pmin, g.msg->unit_pitch()), pmax = std::max(pmax, g.msg->unit_pitch());
    std::printf("f %.1f Hz: pitch amplitude %.4f rad per %.3f m/s -> gain %.2f rad/(m/s)\n", f,
                0.5 * (pmax - pmin), a, 0.5 * (pmax - pmin) / a);
  }
  Harness h;
  h.add("sim", "sim", kSim);
  auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
  h.start();
  for (int i = 0; i < 600; ++i) {  // constant acceleration 0.2 m/s^2 for 3 s
    const double v = 0.2 * std::min(3.0, i * 0.01);
    peral::msg::WheelCommand w;
    w.left(v / 0.035);
    w.right(v / 0.035);
    h.inject("drive/wheels", w);
    h.run_for(0.01);
  }
  for (const auto& g : gt)
    if (static_cast<int>(std::lround(g.at.sec() * 100)) % 25 == 0)
      std::printf("t %.2f pitch %.4f v %.3f\n", g.at.sec(), g.msg->unit_pitch(),
                  g.msg->twist().linear().x());
}

TEST(ClosedLoopSim, PlannerReachesAGoalAcrossTheLab) {
  // Map: the lab's terrestrial reference scan (what the mapping component converges to).
  const auto world = peral::sim::World::load(PERAL_SOURCE_DIR "/config/worlds/lab.yaml");
  peral::sim::ReferenceScanConfig rc;
  rc.angular_step_deg = 0.3;
  const auto scan = peral::sim::make_reference_scan(world, rc, 7);
  octomap::OcTree tree(0.05);
  for (const auto& p : scan.voxel_points)
    tree.updateNode(octomap::point3d(p.x(), p.y(), p.z()), true);
  std::stringstream ss;
  tree.writeBinaryData(ss);
  const std::string bytes = ss.str();
  peral::msg::Octomap map;
  map.resolution(0.05);
  map.data(std::vector<std::uint8_t>(bytes.begin(), bytes.end()));
  const auto costmap = peral::planner::CostmapBuilder::build(tree, {});

  Harness h;
  h.add("sim", "sim", kSim);
  h.add("planner", "planner", "{mode: goal, goal: [2.7, 1.0]}", "{odom: sim/odom}");
  h.add("controller", "controller", "{mode: goal, excitation: fixed}", "{odom: sim/odom}");
  auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
  auto& status = h.record<peral::msg::PlannerStatus>("planner/status");
  auto& plan = h.record<nav_msgs::msg::Path>("plan", peral::Qos::latched());
  h.start();
  h.inject("map/octomap", map, peral::Qos::latched());
  double reached_at = -1;
  for (int i = 0; i < 60 && reached_at < 0; ++i) {
    h.run_for(1.0);
    if (!status.empty() &&
        status.back().msg->state() == peral::msg::PlannerStatus_Constants::REACHED)
      reached_at = h.now().sec();
  }
  ASSERT_FALSE(plan.empty());
  double plan_len = 0;
  const auto& poses = plan.front().msg->poses();
  for (std::size_t k = 1; k < poses.size(); ++k)
    plan_len += std::hypot(poses[k].pose().position().x() - poses[k - 1].pose().position().x(),
                           poses[k].pose().position().y() - poses[k - 1].pose().position().y());
  ASSERT_GT(reached_at, 0) << (status.empty() ? "no status" : status.back().msg->text());
  const auto& end = gt.back().msg->robot().position();
  EXPECT_LT(std::hypot(end.x() - 2.7, end.y() - 1.0), 0.2);
  // Around obstacles: the plan is longer than the straight line and the shell kept clear.
  EXPECT_GT(plan_len, std::hypot(2.7 + 2.5, 1.0 + 1.6) + 0.1);
  double clearance = 1e9;
  for (const auto& g : gt) {
    int i, j;
    if (costmap.to_index(g.msg->robot().position().x(), g.msg->robot().position().y(), i, j))
      clearance = std::min(clearance, costmap.distance(i, j));
  }
  EXPECT_GT(clearance, 0.125);
  std::printf("goal reached after %.1f s, plan %.2f m, min clearance %.3f m\n", reached_at,
              plan_len, clearance);
}
