// Component level: lidar_ingest and the mid360 driver loaded as plugins in the lockstep harness.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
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

// Run the lockstep host in small steps until `done` (UDP datagrams are already in the kernel
// buffer, but a loaded machine may take a while to hand them over); generous wall-clock bound.
template <class Pred>
void pump(peral::testing::Harness& h, Pred done, double max_wall_s = 20.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(max_wall_s);
  while (!done() && std::chrono::steady_clock::now() < until) {
    h.run_for(0.01);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

int test_port(int slot) {
  return 42000 + static_cast<int>(::getpid() % 1000) * 14 + slot * 2;  // slots 0..6, below 56000
}

std::vector<std::uint8_t> point_packet(std::uint64_t t_ns, std::uint16_t cnt,
                                       std::uint8_t time_type = 0) {
  lidar_ingest::LivoxHeader hd;
  hd.timestamp = t_ns;
  hd.udp_cnt = cnt;
  hd.time_type = time_type;
  hd.time_interval = 4000;
  std::vector<lidar_ingest::LivoxPoint> pts;
  for (int i = 0; i < 96; ++i) pts.push_back({3.0f, 0.01f * float(i), 0.5f, 50, 0, 0});
  return lidar_ingest::livox::encode_points(hd, pts);
}

// The driver with host time, its diagnostics recorded; packets sent from a second socket.
struct Driver {
  explicit Driver(int slot, const std::string& extra = "") : port(test_port(slot)) {
    h.add("mid360", "lidar",
          "bind_ip: 127.0.0.1\npoint_port: " + std::to_string(port) +
              "\nimu_port: " + std::to_string(port + 1) + "\n" + extra);
    h.start();
  }
  void send(const std::vector<std::uint8_t>& b, int to = 0) {
    ASSERT_TRUE(tx.send_to("127.0.0.1", static_cast<std::uint16_t>(port + to), b));
    if (++sent % 32 == 0) h.run_for(0.002);  // drain: the kernel buffer holds only ~100 datagrams
  }
  double last(const std::string& name) const {
    return diag.empty() ? -1 : counter(*diag.back().msg, name);
  }
  int port;
  int sent{0};
  peral::testing::Harness h;
  peral::testing::Recorder<sensor_msgs::msg::PointCloud2>& clouds{
      h.record<sensor_msgs::msg::PointCloud2>("lidar/raw", Qos::sensor())};
  peral::testing::Recorder<sensor_msgs::msg::Imu>& imu{
      h.record<sensor_msgs::msg::Imu>("imu", Qos::sensor(200))};
  peral::testing::Recorder<msg::Diagnostics>& diag{h.record<msg::Diagnostics>("diagnostics")};
  lidar_ingest::UdpSocket tx;
};
}  // namespace

TEST(Mid360Hostile, ClockResetAndOneStrayStampDoNotStopFrames) {
  Driver d(0);
  std::uint16_t cnt = 0;
  for (int k = 0; k < 60; ++k) d.send(point_packet(10'000'000'000ULL + k * 5'000'000ULL, cnt++));
  d.send(point_packet(10'300'000'000ULL + 3'600'000'000'000ULL, cnt++));  // one packet stamped +1 h
  for (int k = 0; k < 60; ++k) d.send(point_packet(10'300'000'000ULL + k * 5'000'000ULL, cnt++));
  for (int k = 0; k < 60; ++k)
    d.send(point_packet(7'000'000'000ULL + k * 5'000'000ULL, cnt++));  // reset: -3.6 s
  pump(d.h, [&] { return d.clouds.size() >= 8; });
  // 10.0 .. 10.5 (6 frames, the last closed by the reset), then 7.0 and 7.1 on the new timeline.
  ASSERT_EQ(d.clouds.size(), 8u);
  for (std::size_t i = 1; i < d.clouds.size(); ++i)  // host stamps stay monotonic across the reset
    EXPECT_GT(from_msg(d.clouds[i].msg->header().stamp()).ns,
              from_msg(d.clouds[i - 1].msg->header().stamp()).ns)
        << i;
  pump(d.h, [&] { return !d.diag.empty(); });
  EXPECT_EQ(d.last("outlier_packets"), 1);
  EXPECT_EQ(d.last("clock_jumps"), 1);
  EXPECT_EQ(d.last("lost_packets"), 0);
  ASSERT_FALSE(d.diag.empty());
  EXPECT_EQ(d.diag.front().msg->level(), 1);  // WARN in the period of the jump, and it says why
  EXPECT_NE(d.diag.front().msg->text().find("sensor clock jumped"), std::string::npos)
      << d.diag.front().msg->text();
}

TEST(Mid360Hostile, CrcOnByDefaultNonFiniteImuRejectedSwappedPairNotLost) {
  Driver d(1);
  for (std::uint16_t k = 0; k < 40; ++k) {
    const std::uint16_t cnt = k == 11 ? 12 : k == 12 ? 11 : k;  // one swapped pair
    auto b = point_packet(2'000'000'000ULL + cnt * 5'000'000ULL, cnt);
    if (k == 20) b[300] ^= 0x10;  // corrupted in flight
    d.send(b);
    lidar_ingest::LivoxHeader hd;
    hd.timestamp = 2'000'000'000ULL + k * 5'000'000ULL;
    lidar_ingest::LivoxImu m{0, {0, 0, k == 7 ? NAN : 0.1f}, {0, 0, k == 8 ? INFINITY : 1.0f}};
    d.send(lidar_ingest::livox::encode_imu(hd, m), 1);
  }
  pump(d.h, [&] { return d.imu.size() >= 38 && d.clouds.size() >= 1 && !d.diag.empty(); });
  EXPECT_EQ(d.imu.size(), 38u);
  for (const auto& m : d.imu)
    EXPECT_TRUE(std::isfinite(m.msg->angular_velocity().z()) &&
                std::isfinite(m.msg->linear_acceleration().z()));
  EXPECT_EQ(d.last("bad_packet_imu_nonfinite"), 2);
  EXPECT_EQ(d.last("bad_packet_crc"), 1);
  EXPECT_EQ(d.last("reordered_packets"), 1);
  EXPECT_EQ(d.last("lost_packets"), 1);  // the corrupted one, not 65,535
}

TEST(Mid360Hostile, FloodWithOneTimestampKeepsFramesBounded) {
  Driver d(2, "max_frame_points: 20000\nmax_frame_open: 0.5");
  for (std::uint16_t k = 0; k < 3000; ++k) {  // 288,000 points, all at t = 5.0 s (time_interval 0)
    auto same = point_packet(5'000'000'000ULL, k);
    same[3] = same[4] = 0;  // time_interval 0: every point at the header time
    const std::uint32_t crc = lidar_ingest::livox::crc32(same.data() + 28, same.size() - 28);
    std::memcpy(same.data() + 24, &crc, 4);
    d.send(same);
  }
  pump(d.h, [&] { return d.last("packets") >= 2900 && d.clouds.size() >= 1; });
  ASSERT_GE(d.clouds.size(), 1u);  // emitted by the time bound, capped by the point bound
  for (const auto& c : d.clouds) EXPECT_LE(c.msg->width(), 20000u);
  EXPECT_GT(d.last("overflow_points"), 250000);
  EXPECT_NE(d.diag.front().msg->text().find("points dropped"), std::string::npos)
      << d.diag.front().msg->text();
}

// A second sender on the same port (another sensor, a replay tool, a second soak on this
// machine) would interleave its udp_cnt and stamps with the sensor's: 100k "lost" packets and
// late points. The stream locks onto the first sender and refuses the rest, counted and named.
TEST(Mid360Hostile, ASecondSenderIsRefusedAndDoesNotCorruptTheStream) {
  Driver d(4, "relock_after: 0.5");
  lidar_ingest::UdpSocket other;
  std::string why;
  ASSERT_TRUE(other.bind("127.0.0.1", 0, &why)) << why;
  for (std::uint16_t k = 0; k < 60; ++k) {
    d.send(point_packet(3'000'000'000ULL + k * 5'000'000ULL, k));
    ASSERT_TRUE(other.send_to("127.0.0.1", static_cast<std::uint16_t>(d.port),
                              point_packet(900'000'000'000ULL + k * 5'000'000ULL,
                                           static_cast<std::uint16_t>(30'000 + 7 * k))));
  }
  pump(d.h, [&] { return d.last("foreign_packets") >= 60 && d.clouds.size() >= 2; });
  EXPECT_EQ(d.last("foreign_packets"), 60);
  EXPECT_EQ(d.last("packets"), 60);
  EXPECT_EQ(d.last("lost_packets"), 0);
  EXPECT_EQ(d.last("reordered_packets"), 0);
  EXPECT_EQ(d.last("late_points"), 0);
  EXPECT_EQ(d.last("clock_jumps") + d.last("outlier_packets"), 0);
  ASSERT_GE(d.clouds.size(), 2u);
  EXPECT_EQ(CloudView::make(*d.clouds[0].msg)->size(), 20u * 96u);  // 3.0..3.1 s: 20 packets
  bool named = false;
  for (const auto& m : d.diag)
    named |= m.msg->text().find("another sender refused (127.0.0.1:" +
                                std::to_string(other.port())) != std::string::npos;
  EXPECT_TRUE(named) << d.diag.back().msg->text();
  // The first sender goes quiet for longer than relock_after: the other one takes over.
  d.h.run_for(0.8);
  for (std::uint16_t k = 0; k < 30; ++k)
    ASSERT_TRUE(other.send_to("127.0.0.1", static_cast<std::uint16_t>(d.port),
                              point_packet(900'000'000'000ULL + k * 5'000'000ULL, k)));
  pump(d.h, [&] { return d.last("packets") >= 90; });
  EXPECT_EQ(d.last("packets"), 90);
  EXPECT_EQ(d.last("source_changes"), 1);
  EXPECT_EQ(d.last("sequence_restarts"), 1);  // its udp_cnt 0.. is a new counter, not 30 late
  EXPECT_EQ(d.last("duplicate_packets") + d.last("lost_packets"), 0);
}

// IMU configured onto the point port: it arrives from the sensor's other (IMU) port, and still
// gets through, on its own lock; a garbage datagram first does not take the point stream's lock.
TEST(Mid360Hostile, ImuSharingThePointPortHasItsOwnLockAndGarbageTakesNoLock) {
  Driver d(6, "imu_port: 0");
  lidar_ingest::UdpSocket imu_tx;
  std::string why;
  ASSERT_TRUE(imu_tx.bind("127.0.0.1", 0, &why)) << why;
  lidar_ingest::UdpSocket junk;
  ASSERT_TRUE(junk.send_to("127.0.0.1", static_cast<std::uint16_t>(d.port), {1, 2, 3, 4}));
  for (std::uint16_t k = 0; k < 40; ++k) {
    d.send(point_packet(4'000'000'000ULL + k * 5'000'000ULL, k));
    lidar_ingest::LivoxHeader hd;
    hd.timestamp = 4'000'000'000ULL + k * 5'000'000ULL;
    lidar_ingest::LivoxImu m{0, {0, 0, 0.1f}, {0, 0, 1.0f}};
    ASSERT_TRUE(imu_tx.send_to("127.0.0.1", static_cast<std::uint16_t>(d.port),
                               lidar_ingest::livox::encode_imu(hd, m)));
  }
  pump(d.h, [&] { return d.imu.size() >= 40 && d.last("packets") >= 40; });
  EXPECT_EQ(d.imu.size(), 40u);
  EXPECT_EQ(d.last("packets"), 40);
  EXPECT_EQ(d.last("foreign_packets"), 0);
  EXPECT_EQ(d.last("bad_packet_short"), 1) << "the junk datagram is a bad packet, not the sender";
}

TEST(Mid360Hostile, OnlyTheConfiguredSensorIpIsHeardAndABadOneIsAParamError) {
  {
    Driver d(5, "sensor_ip: 127.0.0.2");  // the test sends from 127.0.0.1
    for (std::uint16_t k = 0; k < 40; ++k)
      d.send(point_packet(1'000'000'000ULL + k * 5'000'000ULL, k));
    pump(d.h, [&] { return d.last("foreign_packets") >= 40; });
    EXPECT_EQ(d.last("foreign_packets"), 40);
    EXPECT_EQ(d.last("packets"), 0);
    EXPECT_TRUE(d.clouds.empty());
  }
  peral::testing::Harness h;
  EXPECT_THROW(h.add("mid360", "lidar", "bind_ip: 127.0.0.1\npoint_port: 0\nsensor_ip: 192.168.1"),
               std::exception);
}

TEST(LidarIngestComponent, CleansFramesAndCountsMalformedOnes) {
  peral::testing::Harness h;
  h.add("lidar_ingest", "ingest", "report_period: 0.5\nmin_points: 2");
  auto& out = h.record<sensor_msgs::msg::PointCloud2>("lidar/points", Qos::sensor());
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  std::vector<PointXYZIT> pts{
      {5, 0, 0, 1, 0.02f}, {NAN, 0, 0, 1, 0.01f}, {0.01f, 0, 0, 1, 0.0f}, {0, 4, 1, 1, 0.01f}};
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
  h.add("lidar_ingest", "ingest",
        "min_points: 1\nmount_axis: [0, 0, 2]\nmount_rate: 0.5\nmount_frame: base_mount");
  auto& out = h.record<sensor_msgs::msg::PointCloud2>("lidar/points", Qos::sensor());
  h.start();
  const double a = 0.5 * 3.1;
  // Fixed point (4, 1, 0.5) as seen by the turned sensor: R(z, -a) * P.
  const float x = float(4 * std::cos(a) + 1 * std::sin(a)),
              y = float(-4 * std::sin(a) + 1 * std::cos(a));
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
  const int port = test_port(3);
  peral::testing::Harness h;
  h.add("mid360", "lidar",
        "bind_ip: 127.0.0.1\npoint_port: " + std::to_string(port) +
            "\nimu_port: " + std::to_string(port + 1) + "\ncheck_crc: true\ntime_source: sensor");
  auto& clouds = h.record<sensor_msgs::msg::PointCloud2>("lidar/raw", Qos::sensor());
  auto& imu = h.record<sensor_msgs::msg::Imu>("imu", Qos::sensor(200));
  h.start();
  lidar_ingest::UdpSocket tx;
  // 0.25 s of sensor time: 50 packets of 96 points every 5 ms, IMU every 5 ms, one corrupt packet.
  for (std::uint16_t k = 0; k < 50; ++k) {
    lidar_ingest::LivoxHeader hd;
    hd.timestamp = 2'000'000'000ULL + k * 5'000'000ULL;
    hd.udp_cnt = k;
    hd.time_interval = 4000;
    std::vector<lidar_ingest::LivoxPoint> pts;
    for (int i = 0; i < 96; ++i) pts.push_back({3.0f, 0.01f * float(i), 0.5f, 50, 0, 0});
    auto bytes = lidar_ingest::livox::encode_points(hd, pts);
    if (k == 5) bytes[200] ^= 0x55;
    ASSERT_TRUE(tx.send_to("127.0.0.1", static_cast<std::uint16_t>(port), bytes));
    lidar_ingest::LivoxImu m{0, {0, 0, 0.1f}, {0, 0, 1.0f}};
    ASSERT_TRUE(tx.send_to("127.0.0.1", static_cast<std::uint16_t>(port + 1),
                           lidar_ingest::livox::encode_imu(hd, m)));
    if (k % 10 == 9)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // let the kernel buffer drain
  }
  pump(h, [&] { return imu.size() >= 50 && clouds.size() >= 2; });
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
