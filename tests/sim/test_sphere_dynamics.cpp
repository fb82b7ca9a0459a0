// Pendulum-driven sphere: energy, linearised frequencies, quasi-static swing, rolling
// constraint, steady-state (v, omega) mapping, ramp climbing and the slope limit.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "peral/sim/simulator.hpp"
#include "peral/sim/sphere_dynamics.hpp"

using namespace peral::sim;

namespace {

SphereConfig undamped(JointMode mode) {
  SphereConfig c;
  c.rolling_resistance = 0;
  c.joint_damping = 0;
  c.roll_damping = 0;
  c.joint = mode;
  return c;
}

/// Oscillation frequency [rad/s] of theta from its upward zero crossings (interpolated).
double measured_frequency(SphereDynamics& s, double dt, double duration) {
  std::vector<double> crossings;
  double prev = s.state().theta;
  for (double t = 0; t < duration; t += dt) {
    s.step(dt, 0.0);
    const double cur = s.state().theta;
    if (prev < 0 && cur >= 0) crossings.push_back(t + dt * (-prev / (cur - prev)));
    prev = cur;
  }
  if (crossings.size() < 3) return 0;
  return 2 * M_PI * static_cast<double>(crossings.size() - 1) /
         (crossings.back() - crossings.front());
}

}  // namespace

TEST(SphereDynamics, EnergyConservedWithoutTorqueOrDamping) {
  for (JointMode mode : {JointMode::Free, JointMode::Locked}) {
    SphereDynamics s(undamped(mode));
    s.state().theta = 0.5;  // large swing: nonlinear regime
    // Locked: no relative motion (a joint held at constant non-zero rate would do work).
    s.state().theta_dot = 1.0;
    s.state().phi_dot = mode == JointMode::Locked ? -1.0 : 2.0;
    s.state().psi = 0.2;
    const double e0 = s.energy(0.0);
    double worst = 0;
    for (int i = 0; i < 10000; ++i) {  // 10 s at 1 kHz
      s.step(1e-3, 0.0);
      worst = std::max(worst, std::abs(s.energy(0.0) - e0));
    }
    // Relative to the energy scale of the motion (kinetic + potential swing), < 0.5 %.
    const double scale =
        std::abs(e0 - (-2 * s.config().unit_mass * 9.81 * s.config().unit_com_offset));
    EXPECT_LT(worst / scale, 0.005) << "mode " << int(mode);
  }
}

TEST(SphereDynamics, EnergyConservedOnSlope) {
  SphereDynamics s(undamped(JointMode::Free));
  s.state().theta = 0.3;
  s.state().phi_dot = 3.0;
  const double slope = 0.2, e0 = s.energy(slope);
  double worst = 0;
  for (int i = 0; i < 10000; ++i) {
    s.step(1e-3, slope);
    worst = std::max(worst, std::abs(s.energy(slope) - e0));
  }
  EXPECT_LT(worst / std::abs(e0), 0.005);
}

TEST(SphereDynamics, FreeJointPitchFrequencyMatchesLinearisedValue) {
  SphereDynamics s(undamped(JointMode::Free));
  s.state().theta = 0.02;
  const double w = measured_frequency(s, 1e-3, 10.0);
  EXPECT_NEAR(w / s.free_frequency(), 1.0, 0.05)
      << "measured " << w << " analytic " << s.free_frequency();
  EXPECT_NEAR(s.free_frequency() / (2 * M_PI), 1.77, 0.02);  // built from its parts (PLATFORMS.md)
}

TEST(SphereDynamics, LockedJointPitchFrequencyMatchesRigidRocking) {
  SphereDynamics s(undamped(JointMode::Locked));
  s.state().theta = 0.02;
  const double w = measured_frequency(s, 1e-3, 10.0);
  EXPECT_NEAR(w / s.locked_frequency(), 1.0, 0.05)
      << "measured " << w << " analytic " << s.locked_frequency();
  // Rigid body rocking about the contact point: I = A - 2B + C, not A + 2B + C.
  const auto& c = s.config();
  EXPECT_GT(s.locked_frequency(),
            std::sqrt(c.unit_mass * 9.81 * c.unit_com_offset / (s.A() + 2 * s.B() + s.C())) * 1.2);
}

TEST(SphereDynamics, StiffWheelLoopBehavesLikeLockedJoint) {
  SphereConfig c = ideal_drive(undamped(JointMode::Motor));
  SphereDynamics s(c);
  s.state().theta = 0.02;
  const double w = measured_frequency(s, 1e-3, 10.0);
  EXPECT_NEAR(w / s.locked_frequency(), 1.0, 0.10) << "measured " << w;
}

TEST(SphereDynamics, SteadyAccelerationSwingsUnitToQuasiStaticAngle) {
  SphereConfig c;
  c.rolling_resistance = 0;  // the formula is for pure inertial load
  c.max_wheel_speed = 100;
  SphereDynamics s(c);
  const double a = 0.3, dt = 1e-3;  // [m/s^2]
  double sum = 0;
  int n = 0;
  for (int i = 0; i < 6000; ++i) {
    const double t = i * dt;
    // Smooth onset (raised cosine over 1 s) so the rocking mode is barely excited.
    const double ramp = t < 1.0 ? 0.5 * (t - std::sin(M_PI * t) / M_PI) : t - 0.5;
    const double u = a * ramp / c.wheel_radius;
    s.set_command(u, u);
    s.step(dt, 0.0);
    if (t > 3.0) {
      sum += s.state().theta;
      ++n;
    }
  }
  const double mean = sum / n, expected = s.quasi_static_theta(a);
  EXPECT_GT(expected, 0.0);  // accelerating forward swings the pendulum COM forward ...
  EXPECT_GT(mean, 0.0);      // ... i.e. the LiDAR on top pitches nose-up (see DYNAMICS.md)
  EXPECT_NEAR(mean / expected, 1.0, 0.05) << "mean " << mean << " expected " << expected;
  // Braking mirrors it.
  EXPECT_NEAR(s.quasi_static_theta(-a), -expected, 1e-3);
}

TEST(SphereDynamics, RollingConstraintAndSteadyStateMapping) {
  SphereDynamics s;
  const double v = 0.4, w = 0.5, r = s.config().wheel_radius, d = s.config().wheel_track;
  s.set_command((v - w * d / 2) / r, (v + w * d / 2) / r);
  double path = 0;
  for (int i = 0; i < 15000; ++i) {
    const double phi0 = s.state().phi;
    const double x0 = s.state().x, y0 = s.state().y;
    s.step(1e-3, 0.0);
    path += std::hypot(s.state().x - x0, s.state().y - y0) * ((s.state().phi >= phi0) ? 1 : -1);
  }
  EXPECT_NEAR(path, s.config().shell_radius * s.state().phi, 1e-3);
  EXPECT_NEAR(s.config().shell_radius * s.state().phi_dot, v, 0.02 * v);
  EXPECT_NEAR(s.yaw_rate(), w, 0.02 * w);
  EXPECT_NEAR(0.5 * (s.wheel_left() + s.wheel_right()) * r, v, 0.02 * v);
}

TEST(SphereDynamics, SlopeLimitFromPendulum) {
  SphereDynamics s;
  const auto& c = s.config();
  EXPECT_NEAR(std::sin(s.pendulum_slope_limit()),
              c.unit_mass * c.unit_com_offset / ((c.shell_mass + c.unit_mass) * c.shell_radius),
              1e-12);
  EXPECT_LE(s.max_slope(), s.pendulum_slope_limit());
  EXPECT_GT(s.max_slope(), 14.0 * M_PI / 180.0);
  // On a constant slope steeper than the limit the sphere cannot hold position, let alone climb.
  const double steep = s.max_slope() + 3.0 * M_PI / 180.0;
  const double u = 0.3 / c.wheel_radius;
  s.set_command(u, u);
  for (int i = 0; i < 8000; ++i) s.step(1e-3, steep);
  EXPECT_LT(s.state().phi, 0.0) << "rolled up " << c.shell_radius * s.state().phi << " m";
}

namespace {
/// Drive straight up +x from x0 in a world with one ramp; returns the highest pivot z reached.
double climb(const std::string& yaml, double x0, double y0, double seconds, double* final_x) {
  const World w = World::parse(yaml, "ramp-test", ".");
  SimConfig cfg;
  cfg.lidar_enabled = false;
  cfg.start = Pose2D{x0, y0, 0};
  Simulator sim(w, cfg, 7);
  const double u = 0.3 / cfg.platform.sphere.wheel_radius;
  sim.set_wheels(u, u);
  SimOutput out;
  double zmax = 0;
  for (double t = 0.1; t <= seconds + 1e-9; t += 0.1) {
    out.clear();
    sim.advance_to(t, out);
    zmax = std::max(zmax, sim.truth().robot.translation().z());
  }
  *final_x = sim.truth().robot.translation().x();
  return zmax;
}
}  // namespace

TEST(SphereDynamics, ClimbsThe14DegreeRampOfTheTacticalWorld) {
  const World w = World::load(World::resolve("tactical"));
  ASSERT_FALSE(w.ramps.empty());
  const RampInfo& r = w.ramps.front();
  EXPECT_NEAR(r.angle * 180 / M_PI, 14.0, 1e-9);
  SimConfig cfg;
  cfg.lidar_enabled = false;
  cfg.start = Pose2D{r.foot.x - 1.0, r.foot.y, r.foot.yaw};
  Simulator sim(w, cfg, 3);
  const double u = 0.3 / cfg.platform.sphere.wheel_radius;
  sim.set_wheels(u, u);
  SimOutput out;
  // Up the ramp the creep slip (~7 %) and the speed loop's droop slow it to ~0.1 m/s: drive until
  // it is 0.2 m onto the platform (or 30 s).
  for (double t = 0.1;
       t <= 30.0 && sim.truth().robot.translation().x() <= r.foot.x + r.length + 0.2; t += 0.1)
    sim.advance_to(t, out);
  const double top = r.length * std::tan(r.angle);
  const auto p = sim.truth().robot.translation();
  EXPECT_GT(p.x(), r.foot.x + r.length + 0.2) << "stuck at x = " << p.x();
  EXPECT_NEAR(p.z(), top + cfg.platform.sphere.shell_radius, 0.03);
}

TEST(SphereDynamics, RampSteeperThanTheLimitIsNotClimbed) {
  SphereDynamics ref;
  const double steep_deg = ref.max_slope() * 180 / M_PI + 4.0;
  const std::string yaml =
      "name: steep\nfloor: {x: [-5, 10], y: [-3, 3]}\nobjects:\n"
      "  - ramp: {foot: [0, 0], length: 2.0, width: 2.0, platform: 1.0, angle_deg: " +
      std::to_string(steep_deg) + "}\n";
  const std::string ok =
      "name: ok\nfloor: {x: [-5, 10], y: [-3, 3]}\nobjects:\n"
      "  - ramp: {foot: [0, 0], length: 2.0, width: 2.0, platform: 1.0, angle_deg: 14}\n";
  double xs = 0, xo = 0;
  const double z_steep = climb(yaml, -1.0, 0, 15.0, &xs);
  const double z_ok = climb(ok, -1.0, 0, 15.0, &xo);
  const double top_steep = 2.0 * std::tan(steep_deg * M_PI / 180);
  EXPECT_LT(z_steep, 0.125 + 0.5 * top_steep) << "climbed too high on " << steep_deg << " deg";
  EXPECT_LT(xs, 2.0);
  EXPECT_GT(z_ok, 0.125 + 2.0 * std::tan(14 * M_PI / 180) - 0.03);
  EXPECT_GT(xo, 2.0);
}

TEST(SphereDynamics, RampAFewDegreesBelowTheStaticLimitIsClimbedDynamically) {
  // 3 deg below the static limit of the PLATFORMS.md build (17.3 -> 14.3 deg), driven at 0.3 m/s
  // from a standstill 1 m before the foot: the transient at the foot must not swing the unit over.
  SphereDynamics ref;
  const double deg = ref.max_slope() * 180 / M_PI - 3.0;
  const std::string yaml =
      "name: near\nfloor: {x: [-5, 10], y: [-3, 3]}\nobjects:\n"
      "  - ramp: {foot: [0, 0], length: 2.0, width: 2.0, platform: 1.0, angle_deg: " +
      std::to_string(deg) + "}\n";
  double x = 0;
  const double z = climb(yaml, -1.0, 0, 15.0, &x);
  EXPECT_GT(z, 0.125 + 2.0 * std::tan(deg * M_PI / 180) - 0.03) << deg << " deg";
  EXPECT_GT(x, 2.0) << deg << " deg";
}
