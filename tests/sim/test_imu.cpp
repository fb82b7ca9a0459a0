// IMU: gravity at rest in the right axis and sign, gyro integration reproduces the attitude.
#include <gtest/gtest.h>

#include <cmath>

#include "peral/sim/simulator.hpp"

using namespace peral::sim;

namespace {
World lab() {
  return World::load(World::resolve("lab"));
}

Eigen::Vector3d mean_accel(const std::vector<ImuSample>& s) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& x : s) m += x.accel;
  return m / double(s.size());
}
}  // namespace

TEST(Imu, AtRestMeasuresMinusGravityAlongLidarZ) {
  SimConfig cfg;
  cfg.lidar_enabled = false;
  Simulator sim(lab(), cfg, 21);
  SimOutput out;
  sim.advance_to(2.0, out);
  ASSERT_EQ(out.imu.size(), 400u);  // 200 Hz
  const Eigen::Vector3d a = mean_accel(out.imu);
  EXPECT_NEAR(a.z(), 9.81, 0.1);  // specific force = -g: +9.81 up
  EXPECT_NEAR(a.x(), 0.0, 0.1);
  EXPECT_NEAR(a.y(), 0.0, 0.1);
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  for (const auto& s : out.imu) w += s.gyro;
  EXPECT_LT((w / 400.0).norm(), 0.01);
}

TEST(Imu, StaticTiltShowsGravityOnTheTiltedAxis) {
  SimConfig cfg;
  cfg.lidar_enabled = false;
  cfg.platform.kind = PlatformKind::StaticTilt;
  cfg.platform.tilt_deg = 20;  // nose down
  Simulator sim(lab(), cfg, 22);
  SimOutput out;
  sim.advance_to(1.0, out);
  const Eigen::Vector3d a = mean_accel(out.imu);
  EXPECT_NEAR(a.x(), -9.81 * std::sin(20 * M_PI / 180), 0.1);
  EXPECT_NEAR(a.z(), 9.81 * std::cos(20 * M_PI / 180), 0.1);
}

TEST(Imu, GyroIntegratesToGroundTruthAttitude) {
  for (bool noisy : {false, true}) {
    SimConfig cfg;
    cfg.lidar_enabled = false;
    cfg.ground_truth_rate = 200;
    if (!noisy) {
      cfg.imu.gyro_noise_density = cfg.imu.gyro_bias_walk = cfg.imu.gyro_bias_init = 0;
    }
    Simulator sim(lab(), cfg, 23);
    SimOutput out;
    // Accelerate, turn and brake: the unit pitches and rolls, the base yaws.
    const double r = 0.035;
    for (int i = 1; i <= 100; ++i) {
      const double t = 0.1 * i;
      const double v = t < 5 ? 0.4 : 0.0, w = (t > 2 && t < 7) ? 0.8 : -0.3;
      sim.set_wheels((v - w * 0.06) / r, (v + w * 0.06) / r);
      sim.advance_to(t, out);
    }
    ASSERT_EQ(out.truth.size(), out.imu.size() + 1);  // truth also at t = 0
    Eigen::Matrix3d R = out.truth[0].state.lidar.linear();
    const double dt = 1.0 / 200;
    for (const auto& s : out.imu) {  // midpoint rule: each sample rate holds over its interval
      const Eigen::Vector3d w = s.gyro;
      if (w.norm() > 0) R = R * Eigen::AngleAxisd(w.norm() * dt, w.normalized()).toRotationMatrix();
    }
    const Eigen::Matrix3d Rgt = out.truth.back().state.lidar.linear();
    const double err = Eigen::AngleAxisd(Rgt.transpose() * R).angle();
    EXPECT_LT(err, noisy ? 0.05 : 0.01) << (noisy ? "noisy" : "noise-free");
    // The unit really rocked (otherwise this test would be trivial).
    double max_pitch = 0;
    for (const auto& g : out.truth) max_pitch = std::max(max_pitch, std::abs(g.state.unit_pitch));
    EXPECT_GT(max_pitch, 0.05);
  }
}
