// The sim component in the lead's lockstep harness: 1 s of the lab world, message counts,
// drive/wheels moves the robot, bad params are config errors.
#include <unistd.h>
#include <gtest/gtest.h>

#include <map>

#include <filesystem>
#include <fstream>

#include "harness.hpp"
#include "peral/convert.hpp"
#include "peral/pointcloud.hpp"

using peral::testing::Harness;

TEST(SimComponent, OneSecondOfLabPublishesFramesImuAndTruth) {
  Harness h;
  h.add("sim", "sim", "world: lab\nplatform: sphere\n");
  auto& clouds = h.record<sensor_msgs::msg::PointCloud2>("lidar/raw", peral::Qos::sensor());
  auto& imu = h.record<sensor_msgs::msg::Imu>("imu", peral::Qos::sensor(200));
  auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
  auto& odom = h.record<nav_msgs::msg::Odometry>("sim/odom");
  h.start();
  h.run_for(1.0);
  EXPECT_NEAR(double(clouds.size()), 10.0, 1.0);
  EXPECT_NEAR(double(imu.size()), 200.0, 2.0);
  EXPECT_GE(gt.size(), 99u);
  EXPECT_EQ(odom.size(), gt.size());
  ASSERT_FALSE(clouds.empty());
  std::string why;
  const auto view = peral::CloudView::make(*clouds.front().msg, &why);
  ASSERT_TRUE(view.has_value()) << why;
  EXPECT_TRUE(view->has_time());
  EXPECT_NEAR(double(view->size()), 20000.0, 1000.0);
  EXPECT_EQ(clouds.front().msg->header().frame_id(), "lidar");
  EXPECT_NEAR(imu.back().msg->linear_acceleration().z(), 9.81, 0.3);
  EXPECT_FALSE(h.failed("sim"));
}

TEST(SimComponent, WheelCommandsDriveTheRobot) {
  Harness h;
  h.add("sim", "sim", "world: lab\nlidar_enabled: false\nstart: [-2.5, -1.6, 0]\n");
  auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
  h.start();
  peral::msg::WheelCommand cmd;
  cmd.left(0.3 / 0.035);
  cmd.right(0.3 / 0.035);
  h.inject("drive/wheels", cmd);
  h.run_for(3.0);
  ASSERT_FALSE(gt.empty());
  const auto& p = gt.back().msg->robot().position();
  EXPECT_GT(p.x(), -2.5 + 0.5);
  EXPECT_NEAR(p.y(), -1.6, 0.05);
  // The board's P loop on coarse encoder counts alternates driving and braking ticks at steady
  // speed, so the power is positive on average, not at every sample.
  double power = 0;
  for (const auto& g : gt) power += g.msg->motor_power();
  EXPECT_GT(power / double(gt.size()), 0.0);
}

TEST(SimComponent, BadParamsAreConfigErrors) {
  Harness h;
  EXPECT_ANY_THROW(h.add("sim", "a", "world: no_such_world\n"));
  Harness h2;
  EXPECT_ANY_THROW(h2.add("sim", "b", "platform: hovercraft\n"));
  // A broken world file: the error names the file and line.
  const auto bad = std::filesystem::temp_directory_path() /
                   ("peral_sim_component_bad_world_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(bad) << "name: x\nfloor: {x: [0, 1], y: [0, 1]}\nobjects:\n  - box: {center: [0, "
                        "0, 0], size: [1, -1, 1]}\n";
  Harness h3;
  try {
    h3.add("sim", "c", "world: " + bad.string() + "\n");
    ADD_FAILURE() << "no error for a negative box size";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(bad.filename().string() + ":4"), std::string::npos)
        << e.what();
  }
}

TEST(SimComponent, EveryPlatformRuns) {
  // Each platform carries its LiDAR at its own height (PLATFORMS.md): 0.172 / 0.207 / 0.207 / 0.70
  // m.
  const std::map<std::string, double> height{
      {"sphere", 0.172}, {"wheeled", 0.207}, {"static_tilt", 0.207}, {"rotating", 0.70}};
  for (const char* p : {"sphere", "wheeled", "static_tilt", "rotating"}) {
    Harness h;
    h.add("sim", "sim", std::string("world: corridor\nplatform: ") + p + "\n");
    auto& clouds = h.record<sensor_msgs::msg::PointCloud2>("lidar/raw", peral::Qos::sensor());
    auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
    h.start();
    h.run_for(0.5);
    EXPECT_GE(clouds.size(), 4u) << p;
    ASSERT_FALSE(gt.empty()) << p;
    EXPECT_NEAR(gt.back().msg->lidar().position().z(), height.at(p), 0.005) << p;
    EXPECT_FALSE(h.failed("sim")) << p;
  }
}

TEST(SimComponent, SensorsAndFeedbackArriveAfterTheirLatency) {
  // Each robot-side output is delivered `latency` after the time it describes (to one 1 ms
  // dynamics step); ground truth, for metrics only, is not delayed.
  Harness h;
  h.add("sim", "sim",
        "world: lab\nplatform: sphere\nlidar_latency: 0.040\nimu_latency: 0.007\nfeedback_latency: "
        "0.012\n");
  auto& clouds = h.record<sensor_msgs::msg::PointCloud2>("lidar/raw", peral::Qos::sensor());
  auto& imu = h.record<sensor_msgs::msg::Imu>("imu", peral::Qos::sensor(200));
  auto& fb = h.record<peral::msg::WheelCommand>("drive/feedback", peral::Qos::sensor(20));
  auto& gt = h.record<peral::msg::GroundTruth>("sim/ground_truth");
  h.start();
  h.run_for(1.0);
  auto age = [](const auto& r) { return (r.at - peral::from_msg(r.msg->header().stamp())).sec(); };
  ASSERT_GE(clouds.size(), 8u);
  for (const auto& c : clouds)
    EXPECT_NEAR(age(c), 0.100 + 0.040, 1.1e-3);  // stamp = frame start, 0.1 s frames
  ASSERT_GE(imu.size(), 150u);
  for (const auto& s : imu) EXPECT_NEAR(age(s), 0.007, 1.1e-3);
  ASSERT_GE(fb.size(), 80u);
  for (const auto& f : fb) EXPECT_NEAR(age(f), 0.012, 1.1e-3);
  ASSERT_FALSE(gt.empty());
  for (const auto& g : gt) EXPECT_NEAR(age(g), 0.0, 1.1e-3);
}

TEST(SimComponent, IdealDriveTurnsTheLatenciesOff) {
  Harness h;
  h.add("sim", "sim", "world: lab\nplatform: sphere\nideal_drive: true\n");
  auto& clouds = h.record<sensor_msgs::msg::PointCloud2>("lidar/raw", peral::Qos::sensor());
  h.start();
  h.run_for(0.5);
  ASSERT_FALSE(clouds.empty());
  EXPECT_NEAR((clouds.back().at - peral::from_msg(clouds.back().msg->header().stamp())).sec(), 0.1,
              1e-6);
}
