// Packetizer core: frames on the sensor's shot grid -> Mid-360 packets that the driver's own
// parser reads back to the same points and times; faults injected as configured.
#include <gtest/gtest.h>

#include <map>

#include "peral/lidar_ingest/livox_packet.hpp"
#include "peral/livox_replay/livox_packetizer.hpp"

using namespace peral;
using namespace peral::livox_replay;
namespace livox = peral::lidar_ingest::livox;

namespace {

// A frame of 0.1 s at 200k shots/s starting at `stamp_ns`, returns on every `every`-th shot.
std::vector<lidar_ingest::RawPoint> frame_points(int every, int shots = 20000) {
  std::vector<lidar_ingest::RawPoint> pts;
  for (int k = 0; k < shots; k += every)
    pts.push_back({1.0f + 0.001f * static_cast<float>(k % 997), -2.0f, 0.25f,
                   static_cast<float>(k % 200), static_cast<float>(k) * 5e-6f});
  return pts;
}

}  // namespace

TEST(LivoxPacketizer, FramesBecomeFullPacketsThatParseBackToTheSamePointsAndTimes) {
  LivoxPacketizer pz;
  const std::uint64_t t0 = 5'000'000'000ULL;  // 5 s since power-on, on the 5 us grid
  auto pts = frame_points(3);
  std::vector<OutPacket> pkts = pz.frame(t0, pts);
  auto next = pz.frame(t0 + 100'000'000ULL, frame_points(3));
  pkts.insert(pkts.end(), next.begin(), next.end());
  // 20000 shots / 96 per packet: 208 complete packets from the first frame (the 209th straddles
  // the frame boundary and goes out with the second frame).
  ASSERT_GE(pkts.size(), 209u);
  std::map<std::uint64_t, lidar_ingest::LivoxPoint> got;  // sensor time -> point
  std::uint16_t cnt = 0;
  for (std::size_t i = 0; i < pkts.size(); ++i) {
    const auto& b = pkts[i].bytes;
    ASSERT_EQ(b.size(), livox::kHeaderSize + 96u * 14u);  // 1380 bytes, as the Mid-360 sends
    const auto p = livox::parse(b.data(), b.size(), /*check_crc=*/true);
    ASSERT_TRUE(p.ok) << p.why;
    EXPECT_EQ(p.header.dot_num, 96);
    EXPECT_EQ(p.header.time_interval, 4750);  // 95 shots x 5 us, in 0.1 us
    EXPECT_EQ(p.header.udp_cnt, cnt++);
    EXPECT_EQ(pkts[i].sensor_ns, p.header.timestamp + 95 * 5000);
    for (const auto& q : p.points)
      if (q.x != 0.f || q.y != 0.f || q.z != 0.f) got[q.t_ns] = q;
  }
  // Every return of the first frame is there, at its own time (exact on the grid), within the
  // format's 1 mm coordinate step.
  for (const auto& q : pts) {
    const auto t = t0 + static_cast<std::uint64_t>(std::llround(q.t * 1e9 / 5000.0)) * 5000;
    auto it = got.find(t);
    ASSERT_NE(it, got.end()) << "return at t = " << q.t << " missing";
    EXPECT_NEAR(it->second.x, q.x, 0.0006);
    EXPECT_NEAR(it->second.y, q.y, 0.0006);
    EXPECT_NEAR(it->second.z, q.z, 0.0006);
    EXPECT_EQ(it->second.reflectivity, static_cast<std::uint8_t>(q.intensity));
  }
  EXPECT_EQ(pz.stats().off_grid, 0u);
}

TEST(LivoxPacketizer, ShotsWithoutReturnAreSentAsZeroPoints) {
  LivoxPacketizer pz;
  std::vector<lidar_ingest::RawPoint> one{{3.f, 0.f, 0.f, 10.f, 0.f},
                                          {3.f, 0.f, 0.f, 10.f, 0.0999f}};  // first and last shot
  auto pkts = pz.frame(0, one);
  auto rest = pz.flush();
  pkts.insert(pkts.end(), rest.begin(), rest.end());
  EXPECT_EQ(pkts.size(), 209u) << "a 0.1 s frame spans 20000 shots = 208.3 packets, all sent";
  std::size_t returns = 0;
  for (auto& pk : pkts)
    for (auto& q : livox::parse(pk.bytes.data(), pk.bytes.size(), true).points)
      returns += (q.x != 0.f);
  EXPECT_EQ(returns, 2u);
}

TEST(LivoxPacketizer, InjectedLossReorderAndClockJump) {
  PacketizerConfig c;
  c.loss = 0.1;
  c.reorder = 0.05;
  c.seed = 7;
  LivoxPacketizer pz(c);
  std::vector<OutPacket> pkts;
  for (int f = 0; f < 10; ++f) {
    auto v = pz.frame(static_cast<std::uint64_t>(f) * 100'000'000ULL, frame_points(2));
    pkts.insert(pkts.end(), v.begin(), v.end());
  }
  const double sent = static_cast<double>(pz.stats().packets);
  EXPECT_NEAR(static_cast<double>(pz.stats().lost) / sent, 0.1, 0.03);
  EXPECT_EQ(pkts.size(), pz.stats().packets - pz.stats().lost);
  EXPECT_GT(pz.stats().reordered, 0u);
  int backwards = 0, gaps = 0;
  for (std::size_t i = 1; i < pkts.size(); ++i) {
    const auto a =
        livox::parse(pkts[i - 1].bytes.data(), pkts[i - 1].bytes.size(), true).header.udp_cnt;
    const auto b = livox::parse(pkts[i].bytes.data(), pkts[i].bytes.size(), true).header.udp_cnt;
    backwards += static_cast<std::uint16_t>(b - a) > 0x8000;
    gaps += static_cast<std::uint16_t>(b - a) > 1 && static_cast<std::uint16_t>(b - a) < 0x8000;
  }
  EXPECT_EQ(static_cast<std::uint64_t>(backwards), pz.stats().reordered);
  EXPECT_GT(gaps, 0);
  // Clock jump: timestamps from now on are 3 s earlier.
  pz.set_clock_offset(-3'000'000'000LL);
  auto v = pz.frame(1'000'000'000ULL, frame_points(2));
  ASSERT_FALSE(v.empty());
  const auto h = livox::parse(v.back().bytes.data(), v.back().bytes.size(), true).header;
  EXPECT_LT(h.timestamp, 1'000'000'000ULL - 2'000'000'000ULL + 200'000'000ULL);
  const float g[3] = {0.f, 0.f, 0.1f}, a[3] = {0.f, 0.f, 1.f};
  const auto imu = pz.imu(4'000'000'000ULL, g, a);
  const auto pi = livox::parse(imu.bytes.data(), imu.bytes.size(), true);
  ASSERT_TRUE(pi.ok);
  EXPECT_EQ(pi.header.timestamp, 1'000'000'000ULL);
  EXPECT_FLOAT_EQ(pi.imu.at(0).acc[2], 1.f);
}
