// Serial drive protocol: round trip, corruption and resync; real I/O over a pseudo-terminal pair,
// and the serial_drive plugin against the pty in the harness.
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include "harness.hpp"
#include "peral/controller/reconnect_backoff.hpp"
#include "peral/controller/serial_port.hpp"
#include "peral/controller/serial_protocol.hpp"

using namespace peral::controller;

namespace {

struct Pty {
  int master{-1}, slave{-1};
  std::string name;
  Pty() {
    char buf[256];
    if (openpty(&master, &slave, buf, nullptr, nullptr) == 0) name = buf;
  }
  ~Pty() {
    if (master >= 0) ::close(master);
    if (slave >= 0) ::close(slave);
  }
  std::vector<std::uint8_t> read_master() {
    std::vector<std::uint8_t> out;
    std::uint8_t b[1024];
    for (int tries = 0; tries < 50; ++tries) {
      fd_set s;
      FD_ZERO(&s);
      FD_SET(master, &s);
      timeval tv{0, 20000};
      if (select(master + 1, &s, nullptr, nullptr, &tv) <= 0) break;
      const ssize_t n = ::read(master, b, sizeof b);
      if (n <= 0) break;
      out.insert(out.end(), b, b + n);
    }
    return out;
  }
};

}  // namespace

TEST(SerialProtocol, RoundTripAndKnownCrc) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc16_ccitt(check, 9), 0x29B1);  // CRC-16/CCITT-FALSE check value
  WheelFrame f{kWheelCmd, 513, 1.25f, -7.5f, 1};
  const auto bytes = encode(f);
  ASSERT_EQ(bytes.size(), 2u + 2u + 11u + 2u);
  EXPECT_EQ(bytes[0], 0xA5);
  EXPECT_EQ(bytes[1], 0x5A);
  FrameDecoder d;
  const auto out = d.feed(bytes.data(), bytes.size());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].seq, 513);
  EXPECT_EQ(out[0].left, 1.25f);
  EXPECT_EQ(out[0].right, -7.5f);
  EXPECT_EQ(out[0].flags, 1);
}

TEST(SerialProtocol, CorruptionIsCountedAndTheDecoderResyncs) {
  std::vector<std::uint8_t> stream{0x00, 0xA5, 0x13, 0xFF};  // garbage
  auto good1 = encode({kWheelFeedback, 1, 2.0f, 3.0f, 0});
  auto bad = encode({kWheelFeedback, 2, 4.0f, 5.0f, 0});
  bad[7] ^= 0x40;  // flip a payload bit
  auto good2 = encode({kWheelFeedback, 3, 6.0f, 7.0f, 0});
  std::vector<std::uint8_t> oversize{0xA5, 0x5A, 0x81, 200};
  for (auto* v : {&good1, &bad, &oversize, &good2})
    stream.insert(stream.end(), v->begin(), v->end());
  FrameDecoder d;
  std::vector<WheelFrame> got;
  for (std::uint8_t b : stream) {  // byte by byte, as a UART delivers
    for (auto& f : d.feed(&b, 1)) got.push_back(f);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].seq, 1);
  EXPECT_EQ(got[1].seq, 3);
  EXPECT_EQ(d.counters().crc_errors, 1u);
  EXPECT_EQ(d.counters().bad_length, 1u);
  EXPECT_GT(d.counters().skipped_bytes, 0u);
}

TEST(SerialPort, FramesCrossAPseudoTerminal) {
  Pty pty;
  ASSERT_FALSE(pty.name.empty());
  SerialPort port;
  std::string err;
  ASSERT_TRUE(port.open(pty.name, 115200, &err)) << err;
  const auto cmd = encode({kWheelCmd, 9, 3.5f, -3.5f, 1});
  ASSERT_TRUE(port.write_all(cmd.data(), cmd.size()));
  const auto rx = pty.read_master();
  FrameDecoder d;
  const auto frames = d.feed(rx.data(), rx.size());
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].left, 3.5f);
  const auto fb = encode({kWheelFeedback, 4, 1.0f, 2.0f, 0});
  ASSERT_EQ(::write(pty.master, fb.data(), fb.size()), static_cast<ssize_t>(fb.size()));
  std::uint8_t buf[64];
  long n = 0;
  for (int i = 0; i < 2000 && n == 0; ++i) {  // the pty hands data over asynchronously
    n = port.read_some(buf, sizeof buf);
    if (n == 0) usleep(1000);
  }
  FrameDecoder d2;
  const auto back = d2.feed(buf, static_cast<std::size_t>(std::max(0L, n)));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].right, 2.0f);
  EXPECT_FALSE(port.open("/nonexistent/tty", 115200, &err));
  EXPECT_NE(err.find("/nonexistent/tty"), std::string::npos);
}

TEST(SerialDriveComponent, SendsCommandsAndPublishesFeedback) {
  Pty pty;
  ASSERT_FALSE(pty.name.empty());
  peral::testing::Harness h;
  h.add("serial_drive", "drive", "{device: " + pty.name + ", max_wheel_speed: 10.0}");
  auto& fb = h.record<peral::msg::WheelCommand>("drive/feedback", peral::Qos::sensor(20));
  h.start();
  peral::msg::WheelCommand w;
  w.left(4.0);
  w.right(50.0);  // clamped to 10
  w.mode(1);
  h.inject("drive/wheels", w);
  h.run_for(0.02);
  FrameDecoder d;
  auto rx = pty.read_master();
  auto frames = d.feed(rx.data(), rx.size());
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames[0].left, 4.0f);
  EXPECT_EQ(frames[0].right, 10.0f);
  EXPECT_EQ(frames[0].flags, 1);
  const auto f = encode({kWheelFeedback, 1, 3.9f, 9.8f, 0});
  ASSERT_EQ(::write(pty.master, f.data(), f.size()), static_cast<ssize_t>(f.size()));
  for (int i = 0; i < 400 && fb.empty(); ++i) {  // the pty hands data over asynchronously
    usleep(5000);
    h.run_for(0.01);
  }
  ASSERT_FALSE(fb.empty());
  EXPECT_FLOAT_EQ(static_cast<float>(fb.back().msg->left()), 3.9f);
  // Commands stop: the driver holds the wheels at zero.
  h.run_for(0.5);
  rx = pty.read_master();
  frames = d.feed(rx.data(), rx.size());
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back().left, 0.0f);
  EXPECT_EQ(frames.back().right, 0.0f);
}

TEST(SerialDriveComponent, MissingDeviceIsAConfigError) {
  peral::testing::Harness h;
  EXPECT_THROW(h.add("serial_drive", "drive", "{device: /nonexistent/ttyX}"), std::exception);
  EXPECT_THROW(h.add("serial_drive", "drive2", "{}"), std::exception);
}

TEST(ReconnectBackoff, GrowsToItsCapAndResets) {
  ReconnectBackoff b({0.1, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(b.next(), 0.1);
  EXPECT_DOUBLE_EQ(b.next(), 0.2);
  EXPECT_DOUBLE_EQ(b.next(), 0.4);
  EXPECT_DOUBLE_EQ(b.next(), 0.8);
  EXPECT_DOUBLE_EQ(b.next(), 1.0);
  EXPECT_DOUBLE_EQ(b.next(), 1.0);
  b.reset();
  EXPECT_DOUBLE_EQ(b.next(), 0.1);
}

namespace {

// A drive board the test can unplug and plug back in: a pty whose slave is reached through a
// fixed symlink (as udev gives /dev/serial/by-id/... for a USB adapter), so the component reopens
// the same path after the "device" came back with a new pty.
struct Board {
  std::filesystem::path link;
  int master{-1};
  explicit Board(std::filesystem::path l) : link(std::move(l)) { plug(); }
  ~Board() { unplug(); }
  void plug() {
    int slave = -1;
    char name[256];
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) return;
    ::close(slave);  // only the component holds the slave open, as with a real device node
    std::filesystem::remove(link);
    std::filesystem::create_symlink(name, link);
  }
  void unplug() {
    if (master >= 0) ::close(master);
    master = -1;
    std::filesystem::remove(link);
  }
  std::vector<WheelFrame> read_frames(FrameDecoder& d) {
    std::vector<WheelFrame> out;
    if (master < 0) return out;
    std::uint8_t b[4096];
    for (;;) {
      pollfd p{master, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0 || !(p.revents & POLLIN)) break;
      const ssize_t n = ::read(master, b, sizeof b);
      if (n <= 0) break;
      for (auto& f : d.feed(b, static_cast<std::size_t>(n))) out.push_back(f);
    }
    return out;
  }
};

double counter(const peral::msg::Diagnostics& d, const std::string& key) {
  for (const auto& c : d.counters())
    if (c.name() == key) return c.value();
  return -1.0;
}

}  // namespace

// Unplug the board while driving, plug it back: the driver reports the loss, reopens the same
// path with back-off, commands zero wheels first and holds them for reconnect_hold, then passes
// commands again; heartbeats flow throughout the connected periods.
TEST(SerialDriveComponent, SurvivesUnplugAndReplug) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("peral_serial_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  Board board(dir / "ttyDRIVE");
  ASSERT_GE(board.master, 0);
  peral::testing::Harness h;
  h.add("serial_drive", "drive",
        "{device: " + board.link.string() +
            ", heartbeat_rate: 10, reconnect_hold: 0.3, reconnect_max_interval: 0.4}");
  auto& diag = h.record<peral::msg::Diagnostics>("diagnostics");
  h.start();
  peral::msg::WheelCommand w;
  w.left(4.0);
  w.right(4.0);
  w.mode(1);
  FrameDecoder d;
  std::vector<WheelFrame> before;
  for (int i = 0; i < 100; ++i) {  // 1 s of commands at 100 Hz
    h.inject("drive/wheels", w);
    h.run_for(0.01);
    for (auto& f : board.read_frames(d)) before.push_back(f);
  }
  for (int i = 0; i < 100 && before.size() < 100; ++i) {  // the pty hands data over asynchronously
    usleep(2000);
    for (auto& f : board.read_frames(d)) before.push_back(f);
  }
  const auto count = [](const std::vector<WheelFrame>& v, std::uint8_t type) {
    return std::count_if(v.begin(), v.end(), [&](const WheelFrame& f) { return f.type == type; });
  };
  EXPECT_GE(count(before, kHeartbeat), 8) << "heartbeat at 10 Hz for 1 s";
  ASSERT_GE(count(before, kWheelCmd), 50);
  EXPECT_EQ(
      std::find_if(before.rbegin(), before.rend(), [](auto& f) { return f.type == kWheelCmd; })
          ->left,
      4.0f);

  board.unplug();
  for (int i = 0; i < 100; ++i) {  // 1 s unplugged, still commanded
    h.inject("drive/wheels", w);
    h.run_for(0.01);
  }
  h.run_for(1.1);  // at least one diagnostics report while disconnected
  bool reported = false;
  for (const auto& r : diag)
    if (r.msg->component() == "drive" && counter(*r.msg, "connected") == 0.0 &&
        counter(*r.msg, "disconnects") >= 1.0)
      reported = true;
  EXPECT_TRUE(reported) << "diagnostics report the lost board";

  board.plug();
  w.left(5.0);
  w.right(5.0);
  std::vector<WheelFrame> after;
  for (int i = 0; i < 300;
       ++i) {  // up to 3 s: reopen (back-off <= 0.4 s), hold 0.3 s, then commands
    h.inject("drive/wheels", w);
    h.run_for(0.01);
    usleep(500);
    for (auto& f : board.read_frames(d)) after.push_back(f);
    if (count(after, kWheelCmd) > 0 && after.back().type == kWheelCmd && after.back().left == 5.0f)
      break;
  }
  std::vector<WheelFrame> cmds;
  for (auto& f : after)
    if (f.type == kWheelCmd) cmds.push_back(f);
  ASSERT_FALSE(cmds.empty()) << "no command after replug";
  EXPECT_EQ(cmds.front().left, 0.0f) << "first command after reconnect must stop the wheels";
  EXPECT_EQ(cmds.front().right, 0.0f);
  EXPECT_EQ(cmds.back().left, 5.0f) << "commands pass again after the hold";
  // Zero frames during the hold: at 100 Hz input and a 0.3 s hold, at least two zero commands
  // (the >= 10 Hz watchdog repeat) come before the first non-zero one.
  const auto first_moving =
      std::find_if(cmds.begin(), cmds.end(), [](auto& f) { return f.left != 0.0f; });
  EXPECT_GE(std::distance(cmds.begin(), first_moving), 2);
  EXPECT_GE(count(after, kHeartbeat), 1);
  h.stop();
  std::filesystem::remove_all(dir);
}

TEST(SerialDriveComponent, WaitForDeviceStartsWithoutTheBoard) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("peral_serial_w" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto link = dir / "ttyLATE";
  peral::testing::Harness h;
  h.add("serial_drive", "drive",
        "{device: " + link.string() + ", wait_for_device: true, reconnect_max_interval: 0.2}");
  h.start();
  h.run_for(0.5);
  Board board(link);  // the adapter enumerates after the robot process started
  FrameDecoder d;
  std::vector<WheelFrame> got;
  for (int i = 0; i < 300 && got.empty(); ++i) {
    h.run_for(0.01);
    usleep(1000);
    got = board.read_frames(d);
  }
  ASSERT_FALSE(got.empty()) << "the driver never opened the late device";
  h.stop();
  std::filesystem::remove_all(dir);
}
