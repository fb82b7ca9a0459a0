// End to end, as on the robot but with the simulator as the sensor: sim frames -> livox_replay ->
// UDP packets on 127.0.0.1 -> mid360 driver -> lidar_ingest, compared with the same frames fed
// to a second lidar_ingest directly. The points must come out the same: count, coordinates
// within the format's 1 mm step, per-point times within its 0.1 us time_interval unit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <thread>

#include "harness.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/pointcloud.hpp"

using namespace peral;

TEST(LivoxReplay, SimFramesThroughPacketsAndTheDriverComeOutUnchanged) {
  const int port = 44000 + static_cast<int>(::getpid() % 4000) * 2;
  peral::testing::Harness h;
  h.add("sim", "sim", "{world: lab, platform: sphere}",
        "{lidar/raw: sensor/lidar_raw, imu: sensor/imu}");
  h.add("livox_replay", "replay",
        "{point_port: " + std::to_string(port) + ", imu_port: " + std::to_string(port + 1) + "}");
  h.add("mid360", "mid360",
        "{bind_ip: 127.0.0.1, point_port: " + std::to_string(port) +
            ", imu_port: " + std::to_string(port + 1) + ", check_crc: true, time_source: sensor}");
  const std::string clean =
      "{min_points: 1, blind: 0.05, self_sphere: false, self_box: false, downsample: none";
  h.add("lidar_ingest", "via_packets", clean + ", input: lidar/raw, output: points/via_packets}");
  h.add("lidar_ingest", "direct", clean + ", input: sensor/lidar_raw, output: points/direct}");
  auto& via = h.record<sensor_msgs::msg::PointCloud2>("points/via_packets", Qos::sensor(50));
  auto& direct = h.record<sensor_msgs::msg::PointCloud2>("points/direct", Qos::sensor(50));
  auto& imu = h.record<sensor_msgs::msg::Imu>("imu", Qos::sensor(400));
  h.start();
  // Lockstep: loopback UDP is delivered in the sender's call, but give the driver's socket a
  // moment of wall time every few simulated milliseconds so its buffer never overflows.
  for (int i = 0; i < 150 && via.size() < 8; ++i) {
    h.run_for(0.01);
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  ASSERT_GE(via.size(), 5u) << "frames through packets";
  EXPECT_GT(imu.size(), 100u) << "IMU packets decoded";
  std::map<std::int64_t, const sensor_msgs::msg::PointCloud2*> by_stamp;
  for (auto& r : direct) by_stamp[from_msg(r.msg->header().stamp()).ns] = r.msg.get();
  int compared = 0;
  std::size_t points = 0;
  double worst_d = 0, worst_dt = 0;
  for (std::size_t f = 1; f + 1 < via.size(); ++f) {  // the first and last windows are partial
    const auto stamp = from_msg(via[f].msg->header().stamp()).ns;
    auto it = by_stamp.find(stamp);
    ASSERT_NE(it, by_stamp.end()) << "no direct frame with stamp " << stamp;
    auto a = CloudView::make(*via[f].msg);
    auto b = CloudView::make(*it->second);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->size(), b->size()) << "frame " << f;
    double max_d = 0, max_dt = 0;
    for (std::size_t i = 0; i < a->size(); ++i) {
      max_d = std::max<double>(max_d, (a->xyz(i) - b->xyz(i)).cwiseAbs().maxCoeff());
      max_dt = std::max<double>(max_dt, std::abs(a->time(i) - b->time(i)));
    }
    EXPECT_LE(max_d, 0.0006) << "coordinates within the 1 mm packet step";
    EXPECT_LE(max_dt, 1e-7 + 1e-8) << "per-point times within 0.1 us";
    ++compared;
    points += a->size();
    worst_d = std::max(worst_d, max_d);
    worst_dt = std::max(worst_dt, max_dt);
  }
  std::printf(
      "compared %d frames, %zu points: max coordinate error %.2e m, max time error %.2e s\n",
      compared, points, worst_d, worst_dt);
  EXPECT_GE(compared, 3);
  EXPECT_FALSE(h.failed("mid360"));
  EXPECT_FALSE(h.failed("replay"));
}
