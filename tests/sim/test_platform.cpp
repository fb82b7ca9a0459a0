// Baseline platforms and platform-level behaviour: wheeled stays level, static tilt, rotating
// mount, roll into turns, obstacles stop the robot.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "peral/sim/platform_specs.hpp"
#include "peral/sim/simulator.hpp"

using namespace peral::sim;

namespace {
const World& open_floor() {
  static const World w = World::parse(
      "name: open\nfloor: {x: [-20, 20], y: [-20, 20]}\nstart: [0, 0, 0]\nobjects:\n"
      "  - wall: {from: [6, -5], to: [6, 5], height: 1.0}\n",
      "open", ".");
  return w;
}

std::unique_ptr<Simulator> make(PlatformKind k, double seconds, double v, double w,
                                SimOutput& out) {
  SimConfig cfg;
  cfg.lidar_enabled = false;
  cfg.platform = platform_defaults(k);
  auto sim = std::make_unique<Simulator>(open_floor(), cfg, 5);
  const double r = 0.035, d = 0.12;
  sim->set_wheels((v - w * d / 2) / r, (v + w * d / 2) / r);
  sim->advance_to(seconds, out);
  return sim;
}
}  // namespace

TEST(Platform, NamesParse) {
  PlatformKind k;
  EXPECT_TRUE(parse_platform_kind("sphere", k));
  EXPECT_TRUE(parse_platform_kind("wheeled", k));
  EXPECT_TRUE(parse_platform_kind("static_tilt", k));
  EXPECT_TRUE(parse_platform_kind("rotating", k) && k == PlatformKind::Rotating);
  EXPECT_FALSE(parse_platform_kind("hovercraft", k));
}

TEST(Platform, MecanumBaseStaysLevelAndTracksSpeedWithRollerSlip) {
  SimOutput out;
  auto sim = make(PlatformKind::Wheeled, 3.0, 0.5, 0.0, out);
  double worst = 0;
  for (const auto& g : out.truth)
    worst = std::max({worst, std::abs(g.state.unit_pitch), std::abs(g.state.unit_roll)});
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(worst, 0.0);  // a little vibration and load-transfer pitch
  const auto& mc = sim->platform().config().mecanum;
  EXPECT_NEAR(sim->truth().speed, mc.roller_efficiency * 0.5, 0.03 * 0.5);  // slip: slower than r w
  EXPECT_LT(sim->truth().speed, 0.5);
  EXPECT_NEAR(sim->truth().lidar.translation().z(), 0.207, 1e-6);  // MID360 on the 0.16 m top plate
}

TEST(Platform, MecanumWheelSaturationAndTractionLimitedSlope) {
  const MecanumConfig mc;
  EXPECT_NEAR(MecanumBase(mc).max_slope() * 180 / M_PI,
              std::atan(0.30 / std::sqrt(2.0)) * 180 / M_PI, 1e-9);
  EXPECT_LT(MecanumBase(mc).max_slope(), 14 * M_PI / 180);  // cannot climb the tactical 14 deg ramp
  for (double deg : {6.0, 14.0}) {
    MecanumBase b(mc);
    b.set_command(0.4 / 0.035, 0.4 / 0.035);
    for (int i = 0; i < 5000; ++i) b.step(0.001, deg * M_PI / 180);
    if (deg < 10)
      EXPECT_GT(b.speed(), 0.3) << deg;  // climbs
    else
      EXPECT_LT(b.speed(), 0.0) << deg;  // wheels spin, the base slides back
    EXPECT_EQ(b.traction_limited(), deg > 10) << deg;
  }
  MecanumBase fast(mc);  // 5 m/s asked: wheels saturate at max_wheel_speed
  fast.set_command(5.0 / 0.035, 5.0 / 0.035);
  for (int i = 0; i < 3000; ++i) fast.step(0.001, 0.0);
  EXPECT_NEAR(fast.speed(), mc.roller_efficiency * mc.max_wheel_speed * mc.wheel_radius, 0.05);
}

TEST(Platform, QuadrupedTrotsOnlyWhenWalkingAndLagsTheCommand) {
  SimOutput still;
  make(PlatformKind::Rotating, 2.0, 0.0, 0.0, still);
  for (const auto& g : still.truth) ASSERT_NEAR(g.state.unit_roll, 0.0, 1e-12);
  SimOutput out;
  auto sim = make(PlatformKind::Rotating, 6.0, 0.5, 0.0, out);
  const auto& qc = sim->platform().config().quadruped;
  double zmin = 1e9, zmax = -1e9, rmax = 0, v_at_lag = 0;
  for (const auto& g : out.truth) {
    if (std::abs(g.t - qc.velocity_lag) < 0.005) v_at_lag = g.state.speed;
    if (g.t < 3.0) continue;
    zmin = std::min(zmin, g.state.robot.translation().z());
    zmax = std::max(zmax, g.state.robot.translation().z());
    rmax = std::max(rmax, std::abs(g.state.unit_roll));
  }
  EXPECT_NEAR(0.5 * (zmax - zmin), qc.bob_amplitude, 0.1 * qc.bob_amplitude);
  EXPECT_NEAR(rmax, qc.roll_amplitude, 0.05 * qc.roll_amplitude);
  // First-order lag and the acceleration limit: one time constant in, at most 63 % of the step.
  EXPECT_LE(v_at_lag, 0.5 * (1 - std::exp(-1.0)) + 0.01);
  EXPECT_GE(v_at_lag, std::min(0.5 * (1 - std::exp(-1.0)), qc.max_accel * qc.velocity_lag) - 0.01);
  EXPECT_NEAR(sim->truth().speed, 0.5, 0.01);
  EXPECT_NEAR(lidar_height_at_rest(sim->platform().config()), 0.70, 1e-9);
}

TEST(Platform, StaticTiltPitchesTheLidarNoseDown) {
  SimOutput out;
  auto sim = make(PlatformKind::StaticTilt, 0.5, 0.0, 0.0, out);
  const Eigen::Vector3d fwd = sim->truth().lidar.linear().col(0);
  EXPECT_NEAR(std::asin(-fwd.z()) * 180 / M_PI, 10.0, 1e-6);
}

TEST(Platform, RotatingMountSpinsAtTheConfiguredRate) {
  SimOutput out;
  auto sim = make(PlatformKind::Rotating, 1.0, 0.0, 0.0, out);
  const Eigen::Matrix3d rel = sim->truth().robot.linear().transpose() * sim->truth().lidar.linear();
  const Eigen::AngleAxisd aa(rel);
  EXPECT_NEAR(aa.angle(), 1.0, 1e-3);  // default 1 rad/s about x
  EXPECT_NEAR(std::abs(aa.axis().x()), 1.0, 1e-6);
}

TEST(Platform, RotatingMountKeepsTheImuOnTheBase) {
  // Encoder model: mount angle = rotate_rate * t exactly; the IMU is at the LiDAR origin with the
  // non-rotated LiDAR axes, so at rest it reads gravity on z and no rotation while the LiDAR spins.
  SimOutput out;
  auto sim = make(PlatformKind::Rotating, 2.0, 0.0, 0.0, out);
  const auto& s = sim->truth();
  EXPECT_NEAR(s.mount_angle, 1.0 * sim->time(), 1e-12);
  EXPECT_NEAR((s.imu.translation() - s.lidar.translation()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(s.imu.linear().transpose() * s.robot.linear()).angle(), 0.0, 1e-6);
  const Eigen::Matrix3d spin = s.imu.linear().transpose() * s.lidar.linear();
  EXPECT_TRUE(spin.isApprox(
      Eigen::AngleAxisd(s.mount_angle, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-9));
  ASSERT_GT(out.imu.size(), 300u);
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), acc = Eigen::Vector3d::Zero();
  for (const auto& m : out.imu)
    gyro += m.gyro / double(out.imu.size()), acc += m.accel / double(out.imu.size());
  EXPECT_LT(gyro.norm(), 0.01);  // bias only; a spinning IMU would read 1 rad/s
  EXPECT_NEAR(acc.z(), 9.81, 0.1);
  EXPECT_LT(acc.head<2>().norm(), 0.1);
}

TEST(Platform, SphereLeansIntoALeftTurn) {
  // Only friction at the contact supplies the centripetal force, so the COM must lean in
  // (DYNAMICS.md "Roll"): psi > 0 (COM left) in a left turn, as the quasi-static formula says.
  SimOutput out;
  auto sim = make(PlatformKind::Sphere, 6.0, 0.4, 0.8, out);
  double mean_roll = 0;
  int n = 0;
  for (const auto& g : out.truth)
    if (g.t > 3.0) {
      mean_roll += g.state.unit_roll;
      ++n;
    }
  mean_roll /= n;
  const double expected = sim->platform().sphere().quasi_static_roll(0.4 * 0.8);
  EXPECT_GT(mean_roll, 0.005);  // COM swings in (left) ...
  EXPECT_NEAR(mean_roll, expected, 0.2 * expected);
  const Eigen::Vector3d up_in_robot =
      sim->truth().robot.linear().transpose() * sim->truth().lidar.linear().col(2);
  EXPECT_LT(up_in_robot.y(),
            0.0);  // ... so the LiDAR above the centre tilts out of the turn (right)
  EXPECT_NEAR(sim->truth().yaw_rate, 0.8, 0.03);
}

TEST(Platform, SphereBuiltFromItsPartsKeepsTheLidarInsideTheShell) {
  const PlatformConfig c = platform_defaults(PlatformKind::Sphere);
  const auto& s = c.sphere;
  EXPECT_NEAR(s.shell_mass + s.unit_mass, kPeralTotalMass, 1e-9);
  double parts = 0;
  for (const auto& p : peral_drive_unit_parts()) parts += p.mass;
  EXPECT_NEAR(parts, s.unit_mass, 1e-12);
  EXPECT_GT(s.unit_com_offset, 0.0);  // COM below the centre
  // The SphereConfig{} defaults are these numbers, rounded.
  const SphereConfig d;
  EXPECT_NEAR(d.unit_mass, s.unit_mass, 0.001);
  EXPECT_NEAR(d.unit_com_offset, s.unit_com_offset, 0.0002);
  EXPECT_NEAR(d.unit_inertia, s.unit_inertia, 0.00002);
  EXPECT_NEAR(d.unit_roll_inertia, s.unit_roll_inertia, 0.00002);
  EXPECT_NEAR(d.shell_mass, s.shell_mass, 0.001);
  EXPECT_EQ(validate_platform(c), "");
  // Every swing angle: optical centre stays inside the shell's inner surface.
  Platform pf(c, Pose2D{}, Rng(1));
  for (double th = -M_PI; th <= M_PI; th += 0.05)
    for (double ps = -1.2; ps <= 1.2; ps += 0.2) {
      pf.sphere().state().theta = th;
      pf.sphere().state().psi = ps;
      pf.place({});
      const double d_centre =
          (pf.state().lidar.translation() - pf.state().robot.translation()).norm();
      ASSERT_LT(d_centre, s.shell_radius - kPeralShellThickness) << th << " " << ps;
    }
  PlatformConfig high = c;       // the MID360 raised until its top corners leave the shell
  high.lidar_offset.z() = 0.11;  // optical centre still inside, top corners out
  EXPECT_NE(validate_platform(high).find("stick out"), std::string::npos);
  EXPECT_THROW(Platform(high, Pose2D{}, Rng(1)), std::invalid_argument);
}

TEST(Platform, LidarHeightsAndBlindRadiiAtRest) {
  const auto sphere = platform_defaults(PlatformKind::Sphere),
             mec = platform_defaults(PlatformKind::Wheeled),
             tilt = platform_defaults(PlatformKind::StaticTilt),
             quad = platform_defaults(PlatformKind::Rotating);
  EXPECT_NEAR(lidar_height_at_rest(sphere), 0.172, 1e-9);
  EXPECT_NEAR(lidar_height_at_rest(mec), 0.207, 1e-9);
  const double t7 = std::tan(7 * M_PI / 180);
  EXPECT_NEAR(floor_blind_radius(sphere, -7).min, 0.172 / t7, 1e-3);
  EXPECT_NEAR(floor_blind_radius(mec, -7).max, 0.207 / t7, 1e-3);
  EXPECT_NEAR(floor_blind_radius(tilt, -7).min, 0.207 / std::tan(17 * M_PI / 180), 1e-3);  // ahead
  EXPECT_NEAR(floor_blind_radius(quad, -7).min, 0.70 / t7, 1e-3);  // mount at 0
  EXPECT_LT(floor_blind_radius(quad, -7, M_PI / 2).min,
            0.01);  // rolled 90 deg: looks straight down
}

TEST(Platform, ObstaclesStopTheRobot) {
  for (PlatformKind k : {PlatformKind::Sphere, PlatformKind::Wheeled}) {
    SimOutput out;
    auto sim = make(k, 25.0, 0.4, 0.0, out);  // 10 m of travel towards a wall at x = 6
    EXPECT_LT(sim->truth().robot.translation().x(), 6.0 - 0.05 - 0.12) << int(k);
    EXPECT_GT(sim->truth().robot.translation().x(), 5.0) << int(k);
  }
}

TEST(Platform, ThinChairLegSlightlyOffAxisStopsTheSphere) {
  const World w = World::parse(
      "name: leg\nfloor: {x: [-5, 10], y: [-5, 5]}\nobjects:\n"
      "  - cylinder: {center: [3.0, 0.06], radius: 0.012, height: 0.45}\n",
      "leg", ".");
  SimConfig cfg;
  cfg.lidar_enabled = false;
  Simulator sim(w, cfg, 5);
  sim.set_wheels(0.3 / 0.035, 0.3 / 0.035);
  SimOutput out;
  sim.advance_to(15.0, out);
  EXPECT_LT(sim.truth().robot.translation().x(), 3.0 - 0.1);
  EXPECT_GT(sim.truth().robot.translation().x(), 2.7);
}
