// Component level: lidar_ingest and the mid360 driver loaded as plugins in the lockstep harness.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "harness.hpp"
#include "peral/convert.hpp"
#include "peral/lidar_ingest/livox_packet.hpp"
#include "peral/lidar_ingest/udp_socket.hpp"
#include "peral/pointcloud.hpp"

using namespace peral;

namespace {
double counter(const msg::Diagnostics& d, const std::string& name) {
  for (const auto& c : d.counters())
    if (c.name() == name) return c.value();
  return -1;
}
}  // namespace

TEST(LidarIngestComponent, CleansFramesAndCountsMalformedOnes) {
  peral::testing::Harness h;
  h.add("lidar_ingest", "ingest", "report_period: 0.5\nmin_points: 2");
  auto& out = h.record<sensor_msgs::msg::PointCloud2>("lidar/points", Qos::sensor());
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  std::vector<PointXYZIT> pts{{5, 0, 0, 1, 0.02f}, {NAN, 0, 0, 1, 0.01f}, {0.01f, 0, 0, 1, 0.0f}, {0, 4, 1, 1, 0.01f}};
  h.inject("lidar/raw", make_cloud(pts, "lidar", 1, 0), Qos::sensor());
  auto bad = make_cloud(pts, "lidar", 1, 100);
  bad.data().resize(bad.data().size() - 7);  // truncated
  h.inject("lidar/raw", bad, Qos::sensor());
  h.run_for(0.6);
  ASSERT_EQ(out.size(), 1u);
  auto v = CloudView::make(*out[0].msg);
  ASSERT_TRUE(v.has_value());
  ASSERT_EQ(v->size(), 2u);
  EXPECT_LE(v->time(0), v->time(1));  // sorted
  ASSERT_FALSE(diag.empty());
  const auto& d = *diag.back().msg;
  EXPECT_EQ(counter(d, "reject_malformed"), 1);
  EXPECT_EQ(counter(d, "drop_nonfinite"), 1);
  EXPECT_EQ(counter(d, "drop_blind"), 1);
  EXPECT_EQ(d.level(), 1);  // WARN: a frame was rejected
  EXPECT_FALSE(h.failed("ingest"));
}

TEST(LidarIngestComponent, RotatingMountOutputsTheFixedMountFrame) {
  peral::testing::Harness h;
  // Sensor spinning at 0.5 rad/s about z: at stamp 3 s + t = 0.1 s it has turned 1.55 rad.
  h.add("lidar_ingest", "ingest", "min_points: 1\nmount_axis: [0, 0, 2]\nmount_rate: 0.5\nmount_frame: base_mount");
  auto& out = h.record<sensor_msgs::msg::PointCloud2>("lidar/points", Qos::sensor());
  h.start();
  const double a = 0.5 * 3.1;
  // Fixed point (4, 1, 0.5) as seen by the turned sensor: R(z, -a) * P.
  const float x = float(4 * std::cos(a) + 1 * std::sin(a)), y = float(-4 * std::sin(a) + 1 * std::cos(a));
  std::vector<PointXYZIT> pts{{x, y, 0.5f, 1, 0.1f}};
  h.inject("lidar/raw", make_cloud(pts, "lidar", 3, 0), Qos::sensor());
  h.run_for(0.2);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].msg->header().frame_id(), "base_mount");
  auto v = CloudView::make(*out[0].msg);
  ASSERT_TRUE(v.has_value());
  ASSERT_EQ(v->size(), 1u);
  EXPECT_NEAR(v->point(0).x, 4.0, 1e-4);
  EXPECT_NEAR(v->point(0).y, 1.0, 1e-4);
  EXPECT_NEAR(v->point(0).z, 0.5, 1e-4);
  EXPECT_FALSE(h.failed("ingest"));
}

TEST(Mid360Component, ReceivesCraftedUdpPacketsOnLoopback) {
  const int port = 42000 + static_cast<int>(::getpid() % 4000) * 2;
  peral::testing::Harness h;
  h.add("mid360", "lidar",
        "bind_ip: 127.0.0.1\npoint_port: " + std::to_string(port) + "\nimu_port: " + std::to_string(port + 1) +
            "\ncheck_crc: true\ntime_source: sensor");
  auto& clouds = h.record<sensor_msgs::msg::PointCloud2>("lidar/raw", Qos::sensor());
  auto& imu = h.record<sensor_msgs::msg::Imu>("imu", Qos::sensor(200));
  h.start();
  ingest::UdpSocket tx;
  // 0.25 s of sensor time: 50 packets of 96 points every 5 ms, IMU every 5 ms, one corrupt packet.
  for (std::uint16_t k = 0; k < 50; ++k) {
    ingest::LivoxHeader hd;
    hd.timestamp = 2'000'000'000ULL + k * 5'000'000ULL;
    hd.udp_cnt = k;
    hd.time_interval = 4000;
    std::vector<ingest::LivoxPoint> pts;
    for (int i = 0; i < 96; ++i) pts.push_back({3.0f, 0.01f * i, 0.5f, 50, 0, 0});
    auto bytes = ingest::livox::encode_points(hd, pts);
    if (k == 5) bytes[200] ^= 0x55;
    ASSERT_TRUE(tx.send_to("127.0.0.1", static_cast<std::uint16_t>(port), bytes));
    ingest::LivoxImu m{0, {0, 0, 0.1f}, {0, 0, 1.0f}};
    ASSERT_TRUE(tx.send_to("127.0.0.1", static_cast<std::uint16_t>(port + 1), ingest::livox::encode_imu(hd, m)));
    if (k % 10 == 9) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // let the kernel buffer drain
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  h.run_for(0.05);
  ASSERT_EQ(imu.size(), 50u);
  EXPECT_NEAR(imu[0].msg->linear_acceleration().z(), 9.80665, 1e-5);
  EXPECT_EQ(from_msg(imu[3].msg->header().stamp()).ns, 2'015'000'000);
  ASSERT_EQ(clouds.size(), 2u);  // windows [2.0,2.1), [2.1,2.2) complete; [2.2,2.3) still open
  auto v = CloudView::make(*clouds[0].msg);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->size(), 19u * 96u);  // 20 packets in the first window, one corrupted
  EXPECT_EQ(from_msg(clouds[1].msg->header().stamp()).ns, 2'100'000'000);
  EXPECT_NEAR(v->xyz(5).y(), 0.05f, 1e-6);
  EXPECT_FALSE(h.failed("lidar"));
}
