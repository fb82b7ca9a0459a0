// What the real robots have that an ideal model lacks (PLATFORMS.md "Drive as built"): motor
// deadband, wheel-shell slip and the traction limit, the board's quantised encoders, and the
// latency of the command link. Each test states what the model predicts and checks it.
#include <gtest/gtest.h>

#include <cmath>

#include "peral/sim/platform_specs.hpp"
#include "peral/sim/simulator.hpp"
#include "peral/sim/sphere_dynamics.hpp"

using namespace peral::sim;

namespace {

SphereConfig built_sphere() {
  return platform_defaults(PlatformKind::Sphere).sphere;
}

/// Distance [m] the shell rolls in `seconds` under a constant command u on both wheels.
double roll_distance(const SphereConfig& c, double u, double seconds) {
  SphereDynamics s(c);
  s.set_command(u, u);
  for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) s.step(1e-3, 0.0);
  return c.shell_radius * s.state().phi;
}

const char* kFlat = "name: flat\nfloor: {x: [-20, 20], y: [-20, 20]}\n";

/// Time [s] at which the platform's forward speed first exceeds 0.01 m/s after a step command
/// sent at t_cmd, with the given link latency.
double response_time(PlatformKind kind, double latency, double t_cmd) {
  const World w = World::parse(kFlat, "flat", ".");
  SimConfig cfg;
  cfg.platform = platform_defaults(kind);
  cfg.lidar_enabled = false;
  cfg.ground_truth_rate = 1000.0;
  cfg.link.latency = latency;
  cfg.start = Pose2D{0, 0, 0};
  Simulator sim(w, cfg, 1);
  SimOutput out;
  sim.advance_to(t_cmd, out);
  const double u = 0.3 / cfg.platform.sphere.wheel_radius;
  sim.set_wheels(u, u);
  for (int i = 1; i <= 2000; ++i) {
    out.clear();
    sim.advance_to(t_cmd + 1e-3 * i, out);
    for (const auto& g : out.truth)
      if (g.state.speed > 0.01) return g.t;
  }
  return -1;
}

}  // namespace

TEST(DriveEffects, GearmotorNumbersFollowFromTheDatasheet) {
  // Pololu 25D HP 12 V 46.85:1: 220 rpm / 0.3 A no-load, 5 A / 1.471 N m stall; 3S battery 11.1 V.
  const GearmotorSpec g = peral_gearmotor();
  const double Ra = 12.0 / 5.0, ke = (12.0 - 0.3 * Ra) / (220.0 * 2 * M_PI / 60);
  EXPECT_NEAR(gearmotor_no_load_speed(g), (11.1 - 0.3 * Ra) / ke, 1e-9);
  EXPECT_NEAR(gearmotor_deadband(g), 0.3 * Ra / ke, 1e-9);
  EXPECT_NEAR(gearmotor_no_load_speed(g), 21.2, 0.05);
  EXPECT_NEAR(gearmotor_deadband(g), 1.47, 0.01);
  const SphereConfig c = built_sphere();
  EXPECT_EQ(c.deadband, gearmotor_deadband(g));
  EXPECT_EQ(c.max_wheel_speed, gearmotor_no_load_speed(g));
  EXPECT_GT(c.max_wheel_speed * c.wheel_radius, 0.6);  // the paper's 0.5 m/s plus headroom
}

TEST(DriveEffects, SphereCommandBelowTheDeadbandDoesNotMoveIt) {
  const SphereConfig c = built_sphere();
  ASSERT_GT(c.deadband, 0.0);
  EXPECT_LT(std::abs(roll_distance(c, 0.9 * c.deadband, 3.0)), 1e-3);
  // The same command moves an ideal drive, and a command above the deadband moves the real one.
  EXPECT_GT(roll_distance(ideal_drive(c), 0.9 * c.deadband, 3.0),
            0.5 * 0.9 * c.deadband * c.wheel_radius * 3.0);
  EXPECT_GT(roll_distance(c, 1.2 * c.deadband, 3.0), 0.5 * 1.2 * c.deadband * c.wheel_radius * 3.0);
}

TEST(DriveEffects, MecanumCommandBelowTheDeadbandDoesNotMoveIt) {
  const MecanumConfig c = platform_defaults(PlatformKind::Wheeled).mecanum;
  ASSERT_GT(c.deadband, 0.0);
  auto speed_after = [&](const MecanumConfig& mc, double wheel) {
    MecanumBase b(mc);
    const double u = wheel * mc.wheel_radius / mc.command_radius;  // command convention
    b.set_command(u, u);
    for (int i = 0; i < 2000; ++i) b.step(1e-3, 0.0);
    return b.speed();
  };
  EXPECT_EQ(speed_after(c, 0.9 * c.deadband), 0.0);
  EXPECT_GT(speed_after(c, 1.2 * c.deadband),
            0.8 * c.roller_efficiency * 1.2 * c.deadband * c.wheel_radius);
  MecanumConfig no_db = c;
  no_db.deadband = 0;
  EXPECT_GT(speed_after(no_db, 0.9 * c.deadband), 0.0);
}

TEST(DriveEffects, WheelOdometryOverestimatesTheClimbByTheCreepSlip) {
  // Steady climb of a slope a: tau = (M+m) g R sin a + (c_r + c_j) phi', F = tau / R,
  // m g l sin(theta) = tau - c_j phi', N = m g cos(theta); the wheels creep s = F / (k N), so the
  // wheels' distance r dWheel exceeds the shell's R dPhi by s.
  const SphereConfig c = built_sphere();
  auto run = [&](double slope_deg, double* predicted) {
    SphereDynamics s(c);
    const double a = slope_deg * M_PI / 180, u = 0.2 / c.wheel_radius;
    s.set_command(u, u);
    for (int i = 0; i < 6000; ++i) s.step(1e-3, a);
    const double w0 = s.state().wheel_angle, p0 = s.state().phi;
    double rate = 0;
    for (int i = 0; i < 4000; ++i) {
      s.step(1e-3, a);
      rate += s.state().phi_dot / 4000;
    }
    const double M = c.shell_mass + c.unit_mass, m = c.unit_mass, g = c.gravity, R = c.shell_radius;
    const double tau = M * g * R * std::sin(a) + (c.rolling_resistance + c.joint_damping) * rate;
    const double th = std::asin((tau - c.joint_damping * rate) / (m * g * c.unit_com_offset));
    *predicted = (tau / R) / (c.slip_stiffness * m * g * std::cos(th));
    return c.wheel_radius * (s.state().wheel_angle - w0) / (R * (s.state().phi - p0)) - 1.0;
  };
  double s10 = 0, s0 = 0;
  const double m10 = run(10.0, &s10), m0 = run(0.0, &s0);
  EXPECT_GT(s10, 0.02);  // what the model says: a few percent on 10 deg
  EXPECT_NEAR(m10, s10, 0.1 * s10) << "measured slip " << m10 << " predicted " << s10;
  EXPECT_NEAR(m0, s0, 0.002) << "flat: measured " << m0 << " predicted " << s0;
  EXPECT_LT(m0, 0.005);
  // Rigid wheels: wheel odometry = shell distance.
  SphereDynamics rigid(ideal_drive(c));
  rigid.set_command(0.2 / c.wheel_radius, 0.2 / c.wheel_radius);
  for (int i = 0; i < 5000; ++i) rigid.step(1e-3, 10.0 * M_PI / 180);
  EXPECT_NEAR(c.wheel_radius * rigid.state().wheel_angle,
              c.shell_radius * (rigid.state().phi + rigid.state().theta), 1e-6);
}

TEST(DriveEffects, FrictionLimitsTheShellTorqueAndTheSlope) {
  const SphereConfig c = built_sphere();
  SphereDynamics s(c);
  s.set_command(c.max_wheel_speed, c.max_wheel_speed);  // full step from rest
  bool slid = false;
  for (int i = 0; i < 3000; ++i) {
    s.step(1e-3, 0.0);
    slid = slid || s.sliding();
    ASSERT_LE(std::abs(s.torque()),
              c.traction_mu * s.normal_force(s.state()) * c.shell_radius * 1.02 + 1e-6)
        << i;
  }
  EXPECT_TRUE(slid);
  // The traction limit is below the pendulum's: a slope between the two cannot be climbed with
  // the real wheels, but can with rigid ones.
  const double lim = s.traction_slope_limit();
  ASSERT_LT(lim + 1.5 * M_PI / 180, s.pendulum_slope_limit());
  // Net progress over the second 5 s of a climb from standstill (the first seconds are the swing
  // transient of starting on the slope).
  auto progress = [&](double slope, int* slides) {
    SphereDynamics d(c);
    d.set_command(0.1 / c.wheel_radius, 0.1 / c.wheel_radius);
    *slides = 0;
    double phi5 = 0;
    for (int i = 0; i < 10000; ++i) {
      d.step(1e-3, slope);
      if (i == 4999) phi5 = d.state().phi;
      if (i >= 5000) *slides += d.sliding();
    }
    return c.shell_radius * (d.state().phi - phi5);
  };
  int slides_above = 0, slides_below = 0;
  EXPECT_LT(progress(lim + 1.0 * M_PI / 180, &slides_above), -0.05);  // rolls back, wheels sliding
  EXPECT_GT(slides_above, 2500);
  EXPECT_GT(progress(lim - 2.0 * M_PI / 180, &slides_below), 0.05);  // climbs
  EXPECT_LT(slides_below, slides_above);
}

TEST(DriveEffects, ResponseLagsByTheCommandLatency) {
  for (PlatformKind k : {PlatformKind::Sphere, PlatformKind::Wheeled}) {
    const double t0 = response_time(k, 0.0, 0.5), t50 = response_time(k, 0.05, 0.5);
    ASSERT_GT(t0, 0.5);
    EXPECT_NEAR(t50 - t0, 0.05, 1.5e-3) << "platform " << int(k) << ": " << t0 << " vs " << t50;
  }
}

TEST(DriveEffects, FeedbackIsQuantisedToWholeEncoderCounts) {
  const World w = World::parse(kFlat, "flat", ".");
  SimConfig cfg;
  cfg.lidar_enabled = false;
  cfg.start = Pose2D{0, 0, 0};
  Simulator sim(w, cfg, 1);
  const double u = 0.3 / cfg.platform.sphere.wheel_radius;
  sim.set_wheels(u, u + 1.0);
  SimOutput out;
  sim.advance_to(4.0, out);
  const double T = 1.0 / cfg.feedback_rate, step = 2 * M_PI / (cfg.platform.encoder_cpr * T);
  ASSERT_GT(out.feedback.size(), 300u);
  double sum = 0, truth = 0;
  int n = 0;
  std::size_t k = 0;
  for (const auto& f : out.feedback) {
    EXPECT_NEAR(f.left / step, std::round(f.left / step), 1e-6);
    EXPECT_NEAR(f.right / step, std::round(f.right / step), 1e-6);
    if (f.t > 2.0) sum += f.left, ++n;
  }
  for (const auto& g : out.truth)
    if (g.t > 2.0) truth += g.state.wheel_left, ++k;
  // Counting loses nothing on average: the mean report equals the true mean speed to a fraction of
  // a count.
  EXPECT_NEAR(sum / n, truth / static_cast<double>(k), 0.05 * step);
  EXPECT_GT(step,
            0.2);  // 0.28 rad/s per count at 100 Hz: coarse next to a 0.3 m/s (8.6 rad/s) wheel
}

TEST(DriveEffects, MecanumWheelOdometryRunsAheadOfTheBodyByTheRollerSlip) {
  const World w = World::parse(kFlat, "flat", ".");
  SimConfig cfg;
  cfg.platform = platform_defaults(PlatformKind::Wheeled);
  cfg.lidar_enabled = false;
  cfg.start = Pose2D{0, 0, 0};
  Simulator sim(w, cfg, 1);
  const double u = 0.3 / cfg.platform.mecanum.command_radius;
  sim.set_wheels(u, u);
  SimOutput out;
  sim.advance_to(10.0, out);
  double wheel = 0;
  for (const auto& f : out.feedback)
    wheel += 0.5 * (f.left + f.right) * cfg.platform.mecanum.command_radius / cfg.feedback_rate;
  const double body = sim.truth().distance;
  const double eta = cfg.platform.mecanum.roller_efficiency;
  EXPECT_NEAR(body / wheel, eta, 0.03) << "body " << body << " wheel odometry " << wheel;
  EXPECT_LT(body / wheel, 0.985);
}
