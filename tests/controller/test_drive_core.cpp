// Controller core: wheel kinematics, limits, PID tracking on a kinematic unicycle, safety, manual.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <octomap/OcTree.h>

#include "peral/controller/drive_controller.hpp"
#include "peral/controller/ground_coverage.hpp"

using namespace peral::controller;

namespace {

constexpr double kPi = std::numbers::pi;

/// Circle reference of radius R at speed v, starting at the origin heading +x, centre (0, R).
std::vector<RefSample> circle_ref(double R, double v, double duration, double dt = 0.02) {
  std::vector<RefSample> s;
  for (double t = 0.0; t <= duration + 1e-9; t += dt) {
    const double a = v * t / R;
    s.push_back({t, R * std::sin(a), R - R * std::cos(a), wrap_angle(a), v, v / R});
  }
  return s;
}

struct Unicycle {
  Pose2 p;
  void step(const Twist2& c, double dt) {
    p.x += c.v * dt * std::cos(p.yaw + 0.5 * c.w * dt);
    p.y += c.v * dt * std::sin(p.yaw + 0.5 * c.w * dt);
    p.yaw = wrap_angle(p.yaw + c.w * dt);
  }
};

}  // namespace

TEST(DiffDrive, ConversionIsExact) {
  DiffDrive dd({0.035, 0.12, 20.0, 60.0});
  const WheelSpeeds w = dd.to_wheels({0.3, 1.2});
  EXPECT_DOUBLE_EQ(w.left, (0.3 - 1.2 * 0.06) / 0.035);
  EXPECT_DOUBLE_EQ(w.right, (0.3 + 1.2 * 0.06) / 0.035);
  const Twist2 t = dd.to_twist(w);
  EXPECT_NEAR(t.v, 0.3, 1e-15);
  EXPECT_NEAR(t.w, 1.2, 1e-14);
  const WheelSpeeds spin = dd.to_wheels({0.0, 2.0});
  EXPECT_DOUBLE_EQ(spin.left, -spin.right);
}

TEST(DiffDrive, LimitsHoldForRandomAndAdversarialInputs) {
  const DiffDriveConfig cfg{0.035, 0.12, 20.0, 60.0};
  DiffDrive dd(cfg);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(),
                        1e300,
                        -1e300,
                        0.0,
                        25.0};
  WheelSpeeds prev;
  for (int i = 0; i < 200000; ++i) {
    WheelSpeeds d{u(rng) * 100.0, u(rng) * 100.0};
    if (i % 5 == 0) d.left = bad[i % 7];
    if (i % 7 == 0) d.right = bad[(i / 7) % 7];
    const double dt = (i % 11 == 0) ? bad[i % 7] : 0.01 * (1.0 + u(rng));
    const WheelSpeeds out = dd.limit(d, prev, dt);
    ASSERT_TRUE(std::isfinite(out.left) && std::isfinite(out.right));
    ASSERT_LE(std::abs(out.left), cfg.max_wheel_speed);
    ASSERT_LE(std::abs(out.right), cfg.max_wheel_speed);
    const double step = std::isfinite(dt) && dt > 0 ? cfg.max_wheel_accel * dt : 0.0;
    ASSERT_LE(std::abs(out.left - prev.left), step + 1e-9);
    ASSERT_LE(std::abs(out.right - prev.right), step + 1e-9);
    prev = out;
  }
}

TEST(DiffDrive, SaturationKeepsCurvature) {
  DiffDrive dd({0.035, 0.12, 10.0, 1e9});
  const WheelSpeeds out = dd.limit({30.0, 15.0}, {0.0, 0.0}, 1.0);
  EXPECT_DOUBLE_EQ(out.left, 10.0);
  EXPECT_DOUBLE_EQ(out.right, 5.0);
}

TEST(TrackingController, PidConvergesOnKinematicUnicycle) {
  TrackingController tc;
  ReferenceTrack track;
  ASSERT_TRUE(track.load(circle_ref(1.0, 0.5, 30.0)));
  Unicycle u{{-0.3, 0.25, 0.5}};  // 0.39 m off, 0.5 rad heading error
  const double dt = 0.01;
  double max_late = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * dt;
    const TrackingResult r = tc.step(u.p, track.at(t), dt);
    ASSERT_TRUE(r.valid);
    if (t > 10.0) max_late = std::max(max_late, r.error);
    u.step(r.cmd, dt);
  }
  EXPECT_LT(max_late, 0.005);
}

TEST(TrackingController, RejectsNonFiniteInputs) {
  TrackingController tc;
  const auto r = tc.step({std::nan(""), 0, 0}, {0, 1, 0, 0, 0.5, 0}, 0.01);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.cmd.v, 0.0);
  EXPECT_EQ(r.cmd.w, 0.0);
}

TEST(ReferenceTrack, RejectsBadSamplesAndInterpolates) {
  ReferenceTrack tr;
  std::string why;
  EXPECT_FALSE(tr.load({{0, 0, 0, 0, 0, 0}}, &why));
  EXPECT_FALSE(tr.load({{0, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0}}, &why));
  EXPECT_NE(why.find("increase"), std::string::npos);
  EXPECT_FALSE(tr.load({{0, 0, 0, 0, 0, 0}, {1, std::nan(""), 0, 0, 0, 0}}, &why));
  ASSERT_TRUE(tr.load({{0, 0, 0, kPi - 0.1, 0.2, 0}, {1, 1, 2, -kPi + 0.1, 0.4, 0}}));
  const RefSample m = tr.at(0.5);
  EXPECT_DOUBLE_EQ(m.x, 0.5);
  EXPECT_DOUBLE_EQ(m.y, 1.0);
  EXPECT_NEAR(std::abs(m.yaw), kPi, 1e-9);  // interpolated across the wrap
  EXPECT_DOUBLE_EQ(m.v, 0.3);
  EXPECT_EQ(tr.at(5.0).v, 0.0);
  EXPECT_EQ(tr.at(-1.0).v, 0.0);
}

namespace {
DriveConfig test_config() {
  DriveConfig c;
  c.excitation.mode = ExcitationMode::Off;
  return c;
}
}  // namespace

TEST(DriveController, WatchdogStopsWithinOneCycleOfStaleOdometry) {
  DriveController dc(test_config(), 1);
  ASSERT_TRUE(dc.set_reference(circle_ref(1.0, 0.5, 30.0), 0.0));
  Unicycle u;
  const double dt = 0.01;
  double last_odom = 0.0, stopped_at = -1.0;
  for (int i = 1; i <= 600; ++i) {
    const double t = i * dt;
    if (t <= 2.0) {
      dc.odometry(t, t, u.p, 1e-4);
      last_odom = t;
    }
    const DriveOutput o = dc.step(t);
    if (t < 2.0) {
      ASSERT_EQ(o.mode, DriveMode::Trajectory) << t;
      ASSERT_TRUE(o.active);
    }
    if (o.stop == StopReason::OdometryStale && stopped_at < 0) stopped_at = t;
    if (stopped_at >= 0) {
      ASSERT_EQ(o.wheels.left, 0.0);
      ASSERT_EQ(o.wheels.right, 0.0);
      ASSERT_EQ(o.mode, DriveMode::Stop);
    }
    u.step(DiffDrive().to_twist(o.wheels), dt);
  }
  ASSERT_GT(stopped_at, 0.0);
  EXPECT_GT(stopped_at - last_odom, 0.3 - 1e-9);
  EXPECT_LE(stopped_at - last_odom, 0.3 + dt + 1e-9);
}

TEST(DriveController, DegradedOdometryAndFailedUpstreamStopNextCycle) {
  DriveController dc(test_config(), 1);
  ASSERT_TRUE(dc.set_reference(circle_ref(1.0, 0.5, 30.0), 0.0));
  dc.odometry(0.5, 0.5, {}, 1e-4);
  EXPECT_EQ(dc.step(0.5).stop, StopReason::None);
  dc.odometry(0.51, 0.51, {}, 100.0);  // huge covariance
  EXPECT_EQ(dc.step(0.51).stop, StopReason::OdometryDegraded);
  dc.odometry(0.52, 0.52, {}, 1e-4);
  EXPECT_EQ(dc.step(0.52).stop, StopReason::None);
  dc.safety().diagnostics("lidar_ingest", true);
  const DriveOutput o = dc.step(0.53);
  EXPECT_EQ(o.stop, StopReason::UpstreamFailed);
  EXPECT_EQ(o.wheels.left, 0.0);
  dc.safety().diagnostics("lidar_ingest", false);
  dc.odometry(0.54, 0.54, {}, 1e-4);
  EXPECT_EQ(dc.step(0.54).stop, StopReason::None);
  dc.safety().set_odometry_degraded(true);
  EXPECT_EQ(dc.step(0.55).stop, StopReason::OdometryDegraded);
}

TEST(DriveController, ManualOverrideTakesOverAndTimesOutBack) {
  DriveConfig cfg = test_config();
  cfg.manual_timeout = 0.5;
  DriveController dc(cfg, 1);
  ASSERT_TRUE(dc.set_reference(circle_ref(1.0, 0.5, 30.0), 0.0));
  const DiffDrive dd;
  Unicycle u;
  int manual_steps = 0;
  for (int i = 1; i <= 500; ++i) {
    const double t = i * 0.01;
    dc.odometry(t, t, u.p, 1e-4);
    if (t >= 1.0 && t <= 2.0) dc.manual(t, {-0.2, 0.0});
    const DriveOutput o = dc.step(t);
    if (t > 1.0 && t <= 2.49) {
      ASSERT_EQ(o.mode, DriveMode::Manual) << t;
      ++manual_steps;
      if (t > 1.5) {  // ramped in by now
        const Twist2 tw = dd.to_twist(o.wheels);
        EXPECT_NEAR(tw.v, -0.2, 1e-9);
        EXPECT_NEAR(tw.w, 0.0, 1e-9);
      }
    }
    if (t > 2.51) {
      ASSERT_EQ(o.mode, DriveMode::Trajectory) << t;
    }
    u.step(dd.to_twist(o.wheels), 0.01);
  }
  EXPECT_GT(manual_steps, 140);
}

TEST(DriveController, OutputNeverExceedsLimitsUnderAdversarialInputs) {
  DriveConfig cfg = test_config();
  cfg.excitation.mode = ExcitationMode::Fixed;
  cfg.excitation.amplitude = 10.0;  // absurd request: must still be bounded
  cfg.manual_ignores_odometry = true;
  DriveController dc(cfg, 3);
  ASSERT_TRUE(dc.set_reference(circle_ref(1.0, 0.5, 100.0), 0.0));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  const double bad[] = {nan, inf, -inf, 1e12, -1e12, 1e300};
  WheelSpeeds prev;
  const double umax = cfg.drive.max_wheel_speed;
  for (int i = 1; i <= 100000; ++i) {
    const double t = i * 0.01;
    Pose2 p{u(rng) * 5, u(rng) * 5, u(rng) * 4};
    if (i % 13 == 0) p.x = bad[i % 6];
    if (i % 17 == 0) p.yaw = bad[i % 6];
    dc.odometry(t, (i % 19 == 0) ? bad[i % 6] : t, p, (i % 23 == 0) ? bad[i % 6] : 1e-4);
    if (i % 3 == 0) dc.manual(t, {(i % 29 == 0) ? bad[i % 6] : u(rng) * 50, u(rng) * 100});
    const DriveOutput o = dc.step(t);
    ASSERT_TRUE(std::isfinite(o.wheels.left) && std::isfinite(o.wheels.right));
    ASSERT_LE(std::abs(o.wheels.left), umax);
    ASSERT_LE(std::abs(o.wheels.right), umax);
    if (o.mode != DriveMode::Stop) {
      ASSERT_LE(std::abs(o.wheels.left - prev.left), cfg.drive.max_wheel_accel * 0.01 + 1e-9);
      ASSERT_LE(std::abs(o.wheels.right - prev.right), cfg.drive.max_wheel_accel * 0.01 + 1e-9);
    }
    ASSERT_LE(std::abs(o.excitation.added_v), cfg.excitation.max_added_speed);
    prev = o.wheels;
  }
  EXPECT_GT(dc.counters().rejected_odom, 0u);
  EXPECT_GT(dc.counters().rejected_manual, 0u);
}

TEST(PurePursuit, ReachesTheEndOfAnLShapedPath) {
  PurePursuit pp;
  std::vector<Pose2> path;
  for (int i = 0; i <= 20; ++i) path.push_back({0.1 * i, 0.0, 0.0});
  for (int i = 1; i <= 20; ++i) path.push_back({2.0, 0.1 * i, 0.0});
  pp.set_path(path);
  Unicycle u;
  bool reached = false;
  double max_cross = 0.0;
  for (int i = 0; i < 3000 && !reached; ++i) {
    const PursuitResult r = pp.step(u.p);
    reached = r.reached;
    max_cross = std::max(max_cross, r.cross_error);
    u.step(r.cmd, 0.01);
  }
  EXPECT_TRUE(reached);
  EXPECT_NEAR(u.p.x, 2.0, 0.15);
  EXPECT_NEAR(u.p.y, 2.0, 0.15);
  EXPECT_LT(max_cross, 0.3);
}

TEST(GroundCoverage, ShareOfTheAnnulusWithNearGroundVoxels) {
  octomap::OcTree tree(0.05);
  EXPECT_EQ(GroundCoverage::compute(tree, 0, 0), 0.0);
  // Floor seen only in front of the robot (x > 0), plus a high shelf that must not count.
  for (double x = 0.025; x < 3.0; x += 0.05)
    for (double y = -2.975; y < 3.0; y += 0.05)
      tree.updateNode(octomap::point3d(float(x), float(y), 0.025f), true);
  for (double x = -3.0; x < 0.0; x += 0.05)
    for (double y = -3.0; y < 3.0; y += 0.05)
      tree.updateNode(octomap::point3d(float(x), float(y), 1.5f), true);
  const double c = GroundCoverage::compute(tree, 0, 0);
  EXPECT_NEAR(c, 0.5, 0.05);
  EXPECT_NEAR(GroundCoverage::compute(tree, 20.0, 0), 0.0, 1e-12);
}
