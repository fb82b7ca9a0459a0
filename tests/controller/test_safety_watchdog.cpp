// Pose-plausibility watchdog: odometry that jumps in position or attitude, or reports a speed,
// beyond what the platform can do stops the wheels like stale odometry, and the drive resumes
// only after healthy_for seconds of plausible, valid odometry.
#include <gtest/gtest.h>

#include <cmath>

#include "peral/controller/safety_monitor.hpp"

using namespace peral::controller;

namespace {
OdomSample at(double t, double x, double yaw = 0.0, double speed = 0.3) {
  return {t, x, 0.0, 0.2, std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2), speed};
}

// Feeds 10 Hz odometry moving at 0.3 m/s from t0 to t1; returns the first stop reason seen.
StopReason drive(SafetyMonitor& m, double t0, double t1, double x0, double* x_end = nullptr) {
  StopReason first = StopReason::None;
  double x = x0;
  for (double t = t0; t < t1 - 1e-9; t += 0.1, x += 0.03) {
    m.odometry(t, 1e-4);
    m.plausibility(t, at(t, x));
    const StopReason r = m.check(t + 0.05);
    if (first == StopReason::None) first = r;
  }
  if (x_end) *x_end = x;
  return first;
}
}  // namespace

TEST(SafetyWatchdog, PlausibleMotionDrives) {
  SafetyMonitor m;
  EXPECT_EQ(drive(m, 0.0, 5.0, 0.0), StopReason::None);
  EXPECT_EQ(m.implausible_events(), 0);
}

TEST(SafetyWatchdog, PositionJumpStopsUntilHealthyAgain) {
  SafetyConfig cfg;
  cfg.healthy_for = 1.0;
  SafetyMonitor m(cfg);
  double x = 0;
  ASSERT_EQ(drive(m, 0.0, 2.0, 0.0, &x), StopReason::None);
  // A 1 m jump in one 0.1 s frame: 10 m/s, far beyond the sphere's 0.6 m/s.
  m.odometry(2.0, 1e-4);
  EXPECT_FALSE(m.plausibility(2.0, at(2.0, x + 1.0)));
  EXPECT_EQ(m.check(2.01), StopReason::OdometryImplausible);
  EXPECT_NE(m.implausible_reason().find("position jumped"), std::string::npos)
      << m.implausible_reason();
  // Plausible again from the new position: still stopped for healthy_for, then released.
  for (double t = 2.1; t < 2.95; t += 0.1) {
    m.odometry(t, 1e-4);
    EXPECT_TRUE(m.plausibility(t, at(t, x + 1.0 + 0.3 * (t - 2.0))));
    EXPECT_EQ(m.check(t + 0.01), StopReason::OdometryImplausible) << t;
  }
  m.odometry(3.1, 1e-4);
  m.plausibility(3.1, at(3.1, x + 1.33));
  EXPECT_EQ(m.check(3.11), StopReason::None);
  EXPECT_EQ(m.implausible_events(), 1);
}

TEST(SafetyWatchdog, AttitudeJumpAndReportedSpeedStop) {
  SafetyMonitor m;
  double x = 0;
  drive(m, 0.0, 1.0, 0.0, &x);
  m.odometry(1.0, 1e-4);
  EXPECT_FALSE(m.plausibility(1.0, at(1.0, x, 1.2)));  // 69 deg of yaw in 0.1 s
  EXPECT_NE(m.implausible_reason().find("attitude"), std::string::npos);
  EXPECT_EQ(m.check(1.01), StopReason::OdometryImplausible);

  SafetyMonitor v;
  drive(v, 0.0, 1.0, 0.0, &x);
  v.odometry(1.0, 1e-4);
  EXPECT_FALSE(v.plausibility(1.0, at(1.0, x, 0.0, 3.0)));  // runaway velocity estimate
  EXPECT_EQ(v.check(1.01), StopReason::OdometryImplausible);
}

TEST(SafetyWatchdog, DegradedOdometryRestartsTheHealthyInterval) {
  SafetyConfig cfg;
  cfg.healthy_for = 0.5;
  SafetyMonitor m(cfg);
  double x = 0;
  drive(m, 0.0, 1.0, 0.0, &x);
  m.odometry(1.0, 1e-4);
  m.plausibility(1.0, at(1.0, x + 2.0));
  // The odometry then reports itself degraded (re-initialising) for a second ...
  m.set_odometry_degraded(true);
  for (double t = 1.1; t < 2.0; t += 0.1) {
    m.odometry(t, 1e6);
    m.plausibility(t, at(t, x + 2.0));
    EXPECT_NE(m.check(t + 0.01), StopReason::None);
  }
  // ... and once healthy, the wheels wait another healthy_for before they turn.
  m.set_odometry_degraded(false);
  m.odometry(2.0, 1e-4);
  m.plausibility(2.0, at(2.0, x + 2.03));
  EXPECT_EQ(m.check(2.01), StopReason::OdometryImplausible);
  m.odometry(2.6, 1e-4);
  m.plausibility(2.6, at(2.6, x + 2.2));
  EXPECT_EQ(m.check(2.61), StopReason::None);
}
