// Livox SDK2 packets: round trip of crafted packets, malformed ones rejected with a reason,
// frames assembled on period boundaries, and real UDP delivery over 127.0.0.1.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "peral/lidar_ingest/livox_frame_assembler.hpp"
#include "peral/lidar_ingest/livox_packet.hpp"
#include "peral/lidar_ingest/udp_socket.hpp"

using namespace peral::ingest;

namespace {
std::vector<LivoxPoint> ramp(int n, float x0) {
  std::vector<LivoxPoint> v;
  for (int i = 0; i < n; ++i) v.push_back({x0 + 0.001f * i, -1.5f, 0.25f, static_cast<std::uint8_t>(i), 0, 0});
  return v;
}
LivoxHeader header(std::uint64_t t_ns, std::uint16_t cnt) {
  LivoxHeader h;
  h.timestamp = t_ns;
  h.udp_cnt = cnt;
  h.time_interval = 95 * 10;  // 95 us over 96 points: 1 us spacing
  return h;
}
}  // namespace

TEST(LivoxPacket, CartesianHighRoundTrip) {
  const auto bytes = livox::encode_points(header(1'000'000'000ULL, 7), ramp(96, 2.0f));
  ASSERT_EQ(bytes.size(), 36u + 96u * 14u);
  const LivoxPacket p = livox::parse(bytes.data(), bytes.size(), true);
  ASSERT_TRUE(p.ok) << p.why;
  EXPECT_EQ(p.header.dot_num, 96);
  EXPECT_EQ(p.header.udp_cnt, 7);
  ASSERT_EQ(p.points.size(), 96u);
  EXPECT_NEAR(p.points[10].x, 2.010f, 1e-6);
  EXPECT_NEAR(p.points[10].y, -1.5f, 1e-6);
  EXPECT_EQ(p.points[10].reflectivity, 10);
  EXPECT_EQ(p.points[0].t_ns, 1'000'000'000ULL);
  EXPECT_EQ(p.points[95].t_ns, 1'000'095'000ULL);
}

TEST(LivoxPacket, ImuRoundTripAndFieldOffsets) {
  LivoxImu m{5'000, {0.1f, -0.2f, 0.3f}, {0.01f, 0.02f, 1.0f}};
  const auto bytes = livox::encode_imu(header(5'000, 0), m);
  ASSERT_EQ(bytes.size(), 60u);
  EXPECT_EQ(bytes[10], 0);  // data_type IMU at offset 10
  float acc_z;
  std::memcpy(&acc_z, bytes.data() + 36 + 20, 4);  // acc_z at data offset 20
  EXPECT_EQ(acc_z, 1.0f);
  const LivoxPacket p = livox::parse(bytes.data(), bytes.size(), true);
  ASSERT_TRUE(p.ok);
  ASSERT_EQ(p.imu.size(), 1u);
  EXPECT_EQ(p.imu[0].gyro[1], -0.2f);
  EXPECT_EQ(p.imu[0].t_ns, 5'000u);
}

TEST(LivoxPacket, MalformedPacketsRejectedWithReason) {
  auto good = livox::encode_points(header(1, 0), ramp(96, 1.0f));
  EXPECT_EQ(livox::parse(good.data(), 20).why, "short");
  EXPECT_EQ(livox::parse(nullptr, 0).why, "short");
  auto trunc = good;
  trunc.resize(500);
  EXPECT_EQ(livox::parse(trunc.data(), trunc.size()).why, "length");
  trunc[1] = static_cast<std::uint8_t>(500 & 0xFF), trunc[2] = static_cast<std::uint8_t>(500 >> 8);
  EXPECT_EQ(livox::parse(trunc.data(), trunc.size()).why, "truncated");
  auto bad_type = good;
  bad_type[10] = 9;
  EXPECT_EQ(livox::parse(bad_type.data(), bad_type.size()).why, "data_type");
  auto bad_ver = good;
  bad_ver[0] = 3;
  EXPECT_EQ(livox::parse(bad_ver.data(), bad_ver.size()).why, "version");
  auto bad_crc = good;
  bad_crc[100] ^= 0xFF;
  EXPECT_TRUE(livox::parse(bad_crc.data(), bad_crc.size(), false).ok);
  EXPECT_EQ(livox::parse(bad_crc.data(), bad_crc.size(), true).why, "crc");
  EXPECT_EQ(livox::crc32(reinterpret_cast<const std::uint8_t*>("123456789"), 9), 0xCBF43926u);  // CRC-32 check value
}

TEST(LivoxFrameAssembler, SplitsOnPeriodBoundariesAndCountsLoss) {
  LivoxFrameAssembler a(0.1);
  std::vector<AssembledFrame> frames;
  // 25 packets 5 ms apart starting at 1.02 s: windows [1.0,1.1), [1.1,1.2), ...; packet 3 lost.
  for (std::uint16_t k = 0; k < 25; ++k) {
    if (k == 3) continue;
    const auto bytes = livox::encode_points(header(1'020'000'000ULL + k * 5'000'000ULL, k), ramp(96, 3.0f));
    for (auto& f : a.add(livox::parse(bytes.data(), bytes.size()))) frames.push_back(std::move(f));
  }
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].stamp_ns, 1'000'000'000ULL);
  EXPECT_EQ(frames[0].points.size(), 15u * 96u);  // packets 0..16 minus the lost one (1.02..1.10)
  EXPECT_NEAR(frames[0].points.front().t, 0.02f, 1e-6);
  EXPECT_LT(frames[0].points.back().t, 0.1f);
  EXPECT_EQ(a.stats().lost_packets, 1u);
  auto rest = a.flush();
  ASSERT_TRUE(rest.has_value());
  EXPECT_EQ(rest->stamp_ns, 1'100'000'000ULL);
}

TEST(UdpSocket, CraftedPacketsOverLoopback) {
  UdpSocket rx, tx;
  std::string why;
  ASSERT_TRUE(rx.bind("127.0.0.1", 0, &why)) << why;
  ASSERT_NE(rx.port(), 0);
  std::vector<std::uint8_t> buf;
  EXPECT_FALSE(rx.receive(buf));  // nothing pending: does not block
  for (std::uint16_t k = 0; k < 10; ++k)
    ASSERT_TRUE(tx.send_to("127.0.0.1", rx.port(), livox::encode_points(header(k * 1000ULL, k), ramp(96, 1.0f))));
  int got = 0;
  for (int spin = 0; spin < 200 && got < 10; ++spin) {
    while (rx.receive(buf)) {
      const auto p = livox::parse(buf.data(), buf.size(), true);
      ASSERT_TRUE(p.ok) << p.why;
      EXPECT_EQ(p.header.udp_cnt, got);
      ++got;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(got, 10);
  UdpSocket bad;
  EXPECT_FALSE(bad.bind("not-an-ip", 0, &why));
  EXPECT_NE(why.find("not-an-ip"), std::string::npos);
}
