// Baseline platforms and platform-level behaviour: wheeled stays level, static tilt, rotating
// mount, roll into turns, obstacles stop the robot.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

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

std::unique_ptr<Simulator> make(PlatformKind k, double seconds, double v, double w, SimOutput& out) {
  SimConfig cfg;
  cfg.lidar_enabled = false;
  cfg.platform.kind = k;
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

TEST(Platform, WheeledBaseStaysLevelAndTracksSpeed) {
  SimOutput out;
  auto sim = make(PlatformKind::Wheeled, 3.0, 0.5, 0.0, out);
  double worst = 0;
  for (const auto& g : out.truth) worst = std::max({worst, std::abs(g.state.unit_pitch), std::abs(g.state.unit_roll)});
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(worst, 0.0);  // a little vibration
  EXPECT_NEAR(sim->truth().speed, 0.5, 0.01);
  EXPECT_NEAR(sim->truth().robot.translation().x(), 0.5 * 3.0 - 0.5 * 0.05, 0.05);  // minus the lag
  EXPECT_NEAR(sim->truth().lidar.translation().z(), 0.125 + 0.175, 0.01);
}

TEST(Platform, StaticTiltPitchesTheLidarNoseDown) {
  SimOutput out;
  auto sim = make(PlatformKind::StaticTilt, 0.5, 0.0, 0.0, out);
  const Eigen::Vector3d fwd = sim->truth().lidar.linear().col(0);
  EXPECT_NEAR(std::asin(-fwd.z()) * 180 / M_PI, 20.0, 1e-6);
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
  EXPECT_TRUE(spin.isApprox(Eigen::AngleAxisd(s.mount_angle, Eigen::Vector3d::UnitX()).toRotationMatrix(), 1e-9));
  ASSERT_GT(out.imu.size(), 300u);
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), acc = Eigen::Vector3d::Zero();
  for (const auto& m : out.imu) gyro += m.gyro / double(out.imu.size()), acc += m.accel / double(out.imu.size());
  EXPECT_LT(gyro.norm(), 0.01);  // bias only; a spinning IMU would read 1 rad/s
  EXPECT_NEAR(acc.z(), 9.81, 0.1);
  EXPECT_LT(acc.head<2>().norm(), 0.1);
}

TEST(Platform, SphereRollsIntoALeftTurn) {
  SimOutput out;
  auto sim = make(PlatformKind::Sphere, 4.0, 0.4, 0.8, out);
  double mean_roll = 0;
  int n = 0;
  for (const auto& g : out.truth)
    if (g.t > 2.0) {
      mean_roll += g.state.unit_roll;
      ++n;
    }
  mean_roll /= n;
  EXPECT_LT(mean_roll, -0.005);  // COM swings out (right) ...
  const Eigen::Vector3d up_in_robot = sim->truth().robot.linear().transpose() * sim->truth().lidar.linear().col(2);
  EXPECT_GT(up_in_robot.y(), 0.0);  // ... so the LiDAR tilts into the turn (left)
  EXPECT_NEAR(sim->truth().yaw_rate, 0.8, 0.03);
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
