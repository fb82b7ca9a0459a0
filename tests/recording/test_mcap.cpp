// MCAP writer/reader: what is written reads back (chunked, indexed, footer CRC); a file cut at
// any length or with flipped bytes reads without crashing and reports truncation or an error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "peral/recording/mcap_format.hpp"
#include "peral/recording/mcap_reader.hpp"
#include "peral/recording/mcap_writer.hpp"

namespace fs = std::filesystem;
using namespace peral::recording;

namespace {

fs::path tmp(const std::string& name) {
  auto d = fs::temp_directory_path() / ("peral_mcap_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

// Two channels, `n` messages of growing size, small chunks so there are many.
void write_sample(const fs::path& p, int n, bool close = true, std::size_t chunk = 4096) {
  McapWriter w;
  std::string err;
  ASSERT_TRUE(w.open(p.string(), {chunk, "ros2", "test"}, &err)) << err;
  auto s = w.add_schema("std_msgs/msg/Header", "ros2msg",
                        "builtin_interfaces/Time stamp\nstring frame_id\n");
  auto a = w.add_channel(s, "a", "cdr", {{"offered_qos_profiles", ""}});
  auto b = w.add_channel(s, "b", "cdr");
  for (int i = 0; i < n; ++i) {
    std::vector<std::uint8_t> payload(static_cast<std::size_t>(10 + i),
                                      static_cast<std::uint8_t>(i));
    w.write(i % 3 ? a : b, static_cast<std::uint32_t>(i), 1000u * static_cast<std::uint64_t>(i), 7,
            payload.data(), payload.size());
  }
  if (close) {
    ASSERT_TRUE(w.close()) << w.error();
  } else {
    w.flush();
    w.abandon_for_test();
  }
}

std::vector<McapMessage> read_all(const fs::path& p, McapReadStatus* st = nullptr) {
  McapReader r;
  std::string err;
  std::vector<McapMessage> out;
  if (!r.open(p.string(), &err)) return out;
  McapMessage m;
  while (r.next(m)) out.push_back(m);
  if (st) *st = r.status();
  return out;
}

}  // namespace

TEST(Mcap, RoundTripChunkedWithSummary) {
  auto p = tmp("rt.mcap");
  write_sample(p, 300);
  McapReader r;
  std::string err;
  ASSERT_TRUE(r.open(p.string(), &err)) << err;
  EXPECT_EQ(r.profile(), "ros2");
  McapMessage m;
  int i = 0;
  while (r.next(m)) {
    ASSERT_EQ(m.sequence, static_cast<std::uint32_t>(i));
    ASSERT_EQ(m.log_time, 1000u * static_cast<std::uint64_t>(i));
    ASSERT_EQ(m.data.size(), static_cast<std::size_t>(10 + i));
    ASSERT_EQ(m.data.back(), static_cast<std::uint8_t>(i));
    EXPECT_EQ(r.channels().at(m.channel_id).topic, i % 3 ? "a" : "b");
    ++i;
  }
  EXPECT_EQ(i, 300);
  EXPECT_EQ(r.status().state, McapReadStatus::State::Complete) << r.status().error;
  EXPECT_TRUE(r.status().footer_ok);
  EXPECT_EQ(r.status().summary_messages, 300u);
  EXPECT_GT(r.status().chunks, 10u);
  EXPECT_EQ(r.schemas().at(1).encoding, "ros2msg");
  EXPECT_EQ(r.channels().at(1).metadata.count("offered_qos_profiles"), 1u);
}

TEST(Mcap, FileOfAKilledWriterReadsUpToTheLastChunk) {
  auto p = tmp("killed.mcap");
  write_sample(p, 300, false);
  McapReadStatus st;
  auto msgs = read_all(p, &st);
  EXPECT_EQ(msgs.size(), 300u);  // flushed before the "kill"
  EXPECT_EQ(st.state, McapReadStatus::State::Truncated);
  EXPECT_FALSE(st.footer_ok);
}

TEST(Mcap, EveryTruncationReadsWithoutCrashing) {
  auto p = tmp("full.mcap");
  write_sample(p, 60, true, 512);
  std::ifstream in(p, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::size_t last = 0;
  for (std::size_t cut = 0; cut <= bytes.size(); cut += 7) {
    auto q = tmp("cut.mcap");
    std::ofstream(q, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
    McapReadStatus st;
    auto msgs = read_all(q, &st);
    EXPECT_GE(msgs.size(), last) << "a longer prefix never yields fewer messages (cut " << cut
                                 << ")";
    last = msgs.size();
    if (cut < bytes.size()) {
      EXPECT_FALSE(st.footer_ok) << "a cut file never passes as complete (cut " << cut << ")";
    }
  }
  EXPECT_EQ(last, 60u);
}

TEST(Mcap, FlippedBytesNeverCrash) {
  auto p = tmp("flip_src.mcap");
  write_sample(p, 80, true, 700);
  std::ifstream in(p, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::mt19937 rng(42);
  int errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string b = bytes;
    for (int k = 0; k < 4; ++k) b[rng() % b.size()] = static_cast<char>(rng());
    auto q = tmp("flip.mcap");
    std::ofstream(q, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
    McapReadStatus st;
    auto msgs = read_all(q, &st);
    EXPECT_LE(msgs.size(), 80u + 10u);
    if (st.state == McapReadStatus::State::Error) ++errors;
  }
  EXPECT_GT(errors, 0) << "chunk CRCs catch flipped payload bytes";
}

TEST(Mcap, OpenReportsMissingOrForeignFiles) {
  McapReader r;
  std::string err;
  EXPECT_FALSE(r.open(tmp("nope.mcap").string(), &err));
  EXPECT_NE(err.find("cannot open"), std::string::npos);
  auto q = tmp("foreign.mcap");
  std::ofstream(q) << "hello, not mcap";
  McapReader r2;
  EXPECT_FALSE(r2.open(q.string(), &err));
  EXPECT_NE(err.find("bad magic"), std::string::npos);
}

namespace {
struct RemoveTemp : ::testing::Environment {
  void TearDown() override { fs::remove_all(tmp("x").parent_path()); }
};
const auto* kCleanup = ::testing::AddGlobalTestEnvironment(new RemoveTemp);
}  // namespace
