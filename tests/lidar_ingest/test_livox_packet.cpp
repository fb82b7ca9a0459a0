// Livox SDK2 packets: round trip of crafted packets, malformed ones rejected with a reason,
// frames assembled on period boundaries, and real UDP delivery over 127.0.0.1.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <thread>

#include "peral/lidar_ingest/livox_frame_assembler.hpp"
#include "peral/lidar_ingest/livox_packet.hpp"
#include "peral/lidar_ingest/source_lock.hpp"
#include "peral/lidar_ingest/packet_sequence.hpp"
#include "peral/lidar_ingest/udp_socket.hpp"

using namespace peral::lidar_ingest;

namespace {
std::vector<LivoxPoint> ramp(int n, float x0) {
  std::vector<LivoxPoint> v;
  for (int i = 0; i < n; ++i)
    v.push_back({x0 + 0.001f * float(i), -1.5f, 0.25f, static_cast<std::uint8_t>(i), 0, 0});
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
  EXPECT_EQ(livox::crc32(reinterpret_cast<const std::uint8_t*>("123456789"), 9),
            0xCBF43926u);  // CRC-32 check value
}

TEST(LivoxFrameAssembler, SplitsOnPeriodBoundariesAndCountsLoss) {
  LivoxFrameAssembler a(0.1);
  std::vector<AssembledFrame> frames;
  // 25 packets 5 ms apart starting at 1.02 s: windows [1.0,1.1), [1.1,1.2), ...; packet 3 lost.
  for (std::uint16_t k = 0; k < 25; ++k) {
    if (k == 3) continue;
    const auto bytes =
        livox::encode_points(header(1'020'000'000ULL + k * 5'000'000ULL, k), ramp(96, 3.0f));
    for (auto& f : a.add(livox::parse(bytes.data(), bytes.size()))) frames.push_back(std::move(f));
  }
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].stamp_ns, 1'000'000'000ULL);
  EXPECT_EQ(frames[0].points.size(), 15u * 96u);  // packets 0..16 minus the lost one (1.02..1.10)
  EXPECT_NEAR(frames[0].points.front().t, 0.02f, 1e-6);
  EXPECT_LT(frames[0].points.back().t, 0.1f);
  EXPECT_EQ(a.stats().sequence.lost, 1u);
  auto rest = a.flush();
  ASSERT_TRUE(rest.has_value());
  EXPECT_EQ(rest->stamp_ns, 1'100'000'000ULL);
}

TEST(LivoxPacket, CrcIsCheckedByDefaultAndNonFiniteImuIsRejected) {
  auto bytes = livox::encode_points(header(1, 0), ramp(96, 1.0f));
  bytes[100] ^= 0x01;
  EXPECT_EQ(livox::parse(bytes.data(), bytes.size()).why, "crc");
  for (float bad : {NAN, INFINITY, -INFINITY}) {
    LivoxImu m{0, {0, bad, 0}, {0, 0, 1}};
    const auto b = livox::encode_imu(header(5, 0), m);
    EXPECT_EQ(livox::parse(b.data(), b.size()).why, "imu_nonfinite");
    LivoxImu a{0, {0, 0, 0}, {bad, 0, 1}};
    const auto c = livox::encode_imu(header(5, 0), a);
    EXPECT_EQ(livox::parse(c.data(), c.size()).why, "imu_nonfinite");
  }
}

TEST(PacketSequence, SwappedPairWrapAndRestartAreCountedRight) {
  PacketSequence s;
  for (std::uint16_t k : std::initializer_list<std::uint16_t>{5, 7, 6, 8}) s.add(k);  // one swap
  EXPECT_EQ(s.stats().lost, 0u);
  EXPECT_EQ(s.stats().reordered, 1u);
  PacketSequence
      w;  // across the 16-bit wrap, one lost (65535), one swapped (1 <-> 2), one duplicate
  for (int k : {65532, 65533, 65534, 0, 2, 1, 3, 3, 4}) w.add(static_cast<std::uint16_t>(k));
  EXPECT_EQ(w.stats().lost, 1u);
  EXPECT_EQ(w.stats().reordered, 1u);
  EXPECT_EQ(w.stats().duplicates, 1u);
  PacketSequence r;  // sender restarts its counter far behind: no 30,000 lost, one restart
  for (int k : {30000, 30001, 0, 1, 2}) r.add(static_cast<std::uint16_t>(k));
  EXPECT_EQ(r.stats().lost, 0u);
  EXPECT_EQ(r.stats().restarts, 1u);
  PacketSequence g;  // a real gap, later half filled
  for (int k : {10, 20, 15, 16, 21}) g.add(static_cast<std::uint16_t>(k));
  EXPECT_EQ(g.stats().lost, 7u);
  EXPECT_EQ(g.stats().reordered, 2u);
}

namespace {
std::vector<AssembledFrame> feed(LivoxFrameAssembler& a, std::uint64_t t_ns, std::uint16_t cnt,
                                 std::uint8_t time_type = 0) {
  LivoxHeader h = header(t_ns, cnt);
  h.time_type = time_type;
  const auto bytes = livox::encode_points(h, ramp(96, 3.0f));
  return a.add(livox::parse(bytes.data(), bytes.size()));
}
}  // namespace

TEST(LivoxFrameAssembler, ClockResetBackwardsResumesFramesInANewEpoch) {
  LivoxFrameAssembler a;
  std::vector<AssembledFrame> frames;
  std::uint16_t cnt = 0;
  auto run = [&](std::uint64_t t0, int packets) {
    for (int k = 0; k < packets; ++k)
      for (auto& f : feed(a, t0 + k * 5'000'000ULL, cnt++)) frames.push_back(std::move(f));
  };
  run(10'000'000'000ULL, 60);  // 10.0 .. 10.3 s
  const std::size_t before = frames.size();
  EXPECT_EQ(before, 2u);
  run(7'000'000'000ULL, 60);  // the sensor clock went back 3 s
  EXPECT_EQ(a.stats().clock_jumps, 1u);
  EXPECT_EQ(a.epoch(), 1u);
  ASSERT_GE(frames.size(),
            before + 3);  // the open 10.2 frame, then 7.0 and 7.1 on the new timeline
  EXPECT_EQ(frames.back().stamp_ns, 7'100'000'000ULL);
  EXPECT_EQ(frames.back().epoch, 1u);
  EXPECT_EQ(a.stats().late_points, 0u);
  EXPECT_EQ(a.stats().sequence.lost, 0u);
}

TEST(LivoxFrameAssembler, OnePacketStampedAnHourAheadIsAnOutlier) {
  LivoxFrameAssembler a;
  std::vector<AssembledFrame> frames;
  for (std::uint16_t k = 0; k < 80; ++k) {
    const std::uint64_t t = k == 30 ? 3'600'000'000'000ULL : 1'000'000'000ULL + k * 5'000'000ULL;
    for (auto& f : feed(a, t, k)) frames.push_back(std::move(f));
  }
  EXPECT_EQ(a.stats().outlier_packets, 1u);
  EXPECT_EQ(a.stats().clock_jumps, 0u);
  EXPECT_EQ(a.epoch(), 0u);
  ASSERT_EQ(frames.size(), 3u);  // 1.0, 1.1, 1.2 complete; 1.3 open: the stream never stopped
  EXPECT_EQ(frames.back().stamp_ns, 1'200'000'000ULL);
}

TEST(LivoxFrameAssembler, TimeTypeChangeRestartsTheTimeline) {
  LivoxFrameAssembler a;
  std::vector<AssembledFrame> frames;
  std::uint16_t cnt = 0;
  for (int k = 0; k < 30; ++k)
    for (auto& f : feed(a, 5'000'000'000ULL + k * 5'000'000ULL, cnt++, 0))
      frames.push_back(std::move(f));
  const std::uint64_t ptp = 1'765'000'000'000'000'000ULL;  // PTP locked: UTC nanoseconds
  for (int k = 0; k < 30; ++k)
    for (auto& f : feed(a, ptp + k * 5'000'000ULL, cnt++, 1)) frames.push_back(std::move(f));
  EXPECT_EQ(a.stats().time_type_changes, 1u);
  EXPECT_EQ(a.stats().clock_jumps, 0u);
  ASSERT_GE(frames.size(), 3u);
  EXPECT_EQ(frames.back().stamp_ns, ptp);
  EXPECT_EQ(frames.back().epoch, 1u);
}

TEST(LivoxFrameAssembler, HundredThousandPacketsWithOneTimestampStayBounded) {
  AssemblerConfig cfg;
  cfg.max_points = 100'000;
  LivoxFrameAssembler a(cfg);
  const auto bytes = livox::encode_points(header(42'000'000'000ULL, 0), ramp(96, 3.0f));
  LivoxPacket p = livox::parse(bytes.data(), bytes.size());
  std::size_t frames = 0;
  for (int k = 0; k < 100'000; ++k) {
    p.header.udp_cnt = static_cast<std::uint16_t>(k);
    std::fill(p.points.begin(), p.points.end(),
              p.points.front());              // every point at the one timestamp
    frames += a.add(p, k * 10'000LL).size();  // 10 us apart in host time: 1 s in all
  }
  EXPECT_EQ(frames, 0u);
  EXPECT_EQ(a.stats().points, 9'600'000u);
  EXPECT_EQ(a.stats().overflow_points, 9'500'000u);  // all but max_points dropped, not buffered
  auto f = a.tick(3'000'000'000LL);                  // the open frame outlived period + max_open
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->points.size(), 100'000u);
  EXPECT_EQ(a.stats().stale_frames, 1u);
  EXPECT_FALSE(a.tick(3'100'000'000LL).has_value());
}

TEST(UdpSocket, CraftedPacketsOverLoopback) {
  UdpSocket rx, tx;
  std::string why;
  ASSERT_TRUE(rx.bind("127.0.0.1", 0, &why)) << why;
  ASSERT_NE(rx.port(), 0);
  std::vector<std::uint8_t> buf;
  EXPECT_FALSE(rx.receive(buf));  // nothing pending: does not block
  for (std::uint16_t k = 0; k < 10; ++k)
    ASSERT_TRUE(tx.send_to("127.0.0.1", rx.port(),
                           livox::encode_points(header(k * 1000ULL, k), ramp(96, 1.0f))));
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

TEST(UdpSocket, ASecondBindOfTheSamePortFailsAndTheSenderIsReported) {
  UdpSocket rx, tx, thief;
  std::string why;
  ASSERT_TRUE(rx.bind("127.0.0.1", 0, &why)) << why;
  // With SO_REUSEADDR the second bind succeeded and took every datagram from the first.
  EXPECT_FALSE(thief.bind("127.0.0.1", rx.port(), &why));
  EXPECT_NE(why.find("in use"), std::string::npos) << why;
  ASSERT_TRUE(tx.bind("127.0.0.1", 0, &why)) << why;
  ASSERT_TRUE(tx.send_to("127.0.0.1", rx.port(), {1, 2, 3}));
  std::vector<std::uint8_t> buf;
  std::uint32_t ip = 0;
  std::uint16_t port = 0;
  for (int spin = 0; spin < 400 && !rx.receive(buf, &ip, &port); ++spin)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(buf.size(), 3u);
  EXPECT_EQ(ip, 0x7f000001u);
  EXPECT_EQ(port, tx.port());
}

TEST(SourceLock, LocksOntoTheFirstSenderAndRelocksOnlyAfterSilence) {
  SourceLock l({std::nullopt, 2.0});
  const UdpSource a{0x7f000001, 4000}, b{0x7f000001, 4001};
  EXPECT_TRUE(l.accept(a, 0));
  EXPECT_FALSE(l.accept(b, 1'000'000'000));  // same host, other port: another sender
  EXPECT_TRUE(l.accept(a, 1'500'000'000));
  EXPECT_FALSE(l.accept(b, 3'400'000'000));  // a silent for 1.9 s: not yet
  EXPECT_TRUE(l.accept(b, 3'600'000'000));   // 2.1 s: b takes over
  EXPECT_FALSE(l.accept(a, 3'700'000'000));
  EXPECT_EQ(l.stats().accepted, 3u);
  EXPECT_EQ(l.stats().refused, 3u);
  EXPECT_EQ(l.stats().changes, 1u);
  ASSERT_TRUE(l.locked() && l.last_refused());
  EXPECT_EQ(l.locked()->str(), "127.0.0.1:4001");
  EXPECT_EQ(l.last_refused()->str(), "127.0.0.1:4000");
  // A datagram that does not parse is judged against the lock but never takes it.
  SourceLock g({std::nullopt, 2.0});
  EXPECT_TRUE(g.accept(a, 0, false));  // nothing locked: it is just a bad packet
  EXPECT_FALSE(g.locked());
  EXPECT_TRUE(g.accept(b, 1));
  EXPECT_FALSE(g.accept(a, 2, false));              // from someone else: foreign
  EXPECT_FALSE(g.accept(a, 3'000'000'000, false));  // b silent 3 s: still cannot take it over
  EXPECT_TRUE(g.accept(a, 3'000'000'001));          // a valid packet can
}

TEST(SourceLock, AConfiguredSensorIpIsTheOnlyOneEverAccepted) {
  const auto ip = parse_ipv4("192.168.1.157");
  ASSERT_TRUE(ip);
  EXPECT_EQ(*ip, 0xc0a8019du);
  SourceLock l({ip, 2.0});
  EXPECT_FALSE(l.accept({0x7f000001, 56300}, 0));  // nothing locked yet, still refused
  EXPECT_TRUE(l.accept({*ip, 56300}, 1));
  EXPECT_FALSE(l.accept({0xc0a8019e, 56300}, 10'000'000'000));  // silence does not let it in
  EXPECT_TRUE(l.accept({*ip, 56301}, 10'000'000'001));          // the sensor on a new port does
  EXPECT_EQ(l.stats().changes, 1u);
  for (const char* bad :
       {"", "1.2.3", "1.2.3.4.5", "256.1.1.1", "1.2.3.x", "01234.1.1.1", " 1.2.3.4", "1..2.3"})
    EXPECT_FALSE(parse_ipv4(bad)) << bad;
  EXPECT_EQ(parse_ipv4("0.0.0.0"), 0u);
}
