// Profiler: histogram percentiles, per-callback CPU accounting, report files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "harness.hpp"
#include "latency_histogram.hpp"
#include "peral/host/host.hpp"
#include "profiler.hpp"

using peral::host::LatencyHistogram;
using peral::host::Profiler;

TEST(LatencyHistogram, PercentilesWithinBucketPrecision) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.add(i * 1000);  // 1..1000 us
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.max(), 1'000'000);
  EXPECT_NEAR(static_cast<double>(h.percentile(0.5)), 500e3, 500e3 * 0.07);
  EXPECT_NEAR(static_cast<double>(h.percentile(0.9)), 900e3, 900e3 * 0.07);
  EXPECT_NEAR(static_cast<double>(h.percentile(0.99)), 990e3, 990e3 * 0.07);
  EXPECT_EQ(h.percentile(1.0), 1'000'000);
  EXPECT_EQ(LatencyHistogram().percentile(0.5), 0);
}

TEST(LatencyHistogram, SmallAndHugeValues) {
  LatencyHistogram h;
  h.add(0);
  h.add(3);
  h.add(std::int64_t{1} << 50);  // beyond the last octave: clipped into it, max stays exact
  EXPECT_EQ(h.percentile(0.34), 3);
  EXPECT_EQ(h.max(), std::int64_t{1} << 50);
  EXPECT_EQ(h.percentile(1.0), std::int64_t{1} << 50);
}

TEST(Profiler, CountsCpuOfBusyCallbackNotOfSleep) {
  Profiler p;
  p.begin();
  auto* busy = p.add("a", "timer 10ms");
  auto* dup = p.add("a", "timer 10ms");
  EXPECT_EQ(dup->callback, "timer 10ms #2");
  {
    peral::host::CallbackTimer t(busy, Profiler::steady_ns());
    volatile double x = 0;
    const auto end = Profiler::thread_cpu_ns() + 20'000'000;  // 20 ms of CPU
    while (Profiler::thread_cpu_ns() < end) x = x + 1.0;
  }
  auto r = p.report({{"a", "talker"}}, {});
  ASSERT_EQ(r.components.size(), 1u);
  EXPECT_EQ(r.components[0].calls, 1u);
  EXPECT_GE(r.components[0].cpu_s, 0.019);
  EXPECT_EQ(r.callbacks.front().callback, "timer 10ms");
  EXPECT_GE(r.process_cpu_s, r.callbacks_cpu_s * 0.99);
}

// Always-short callbacks are timed by the steady clock (the CPU clock for the first 128 calls and
// every 64th); a callback that ran long gets the CPU clock for the next 128 calls, so a sleep
// then counts as no CPU. Each call's choice is made from the stats before it runs, so the rule is
// tested on set states (a preempted call would otherwise arm 128 more CPU-clock calls).
TEST(Profiler, CpuClockOnlyNearLongCallsAndEvery64thCall) {
  using peral::host::CallbackTimer;
  Profiler p;
  p.begin();
  auto* quick = p.add("a", "sub imu");
  for (int i = 0; i < 1000; ++i) CallbackTimer t(quick, 0);
  EXPECT_EQ(quick->calls, 1000u);
  EXPECT_GE(quick->cpu_clock_calls, 128u + 14u);  // 0..127, then 128, 192, ..., 960 at least
  EXPECT_LE(quick->cpu_clock_calls, 1000u);
  const auto one_call = [&](std::uint64_t calls, std::uint64_t since_long) {
    quick->calls = calls;
    quick->since_long = since_long;
    const auto before = quick->cpu_clock_calls;
    { CallbackTimer t(quick, 0); }
    return quick->cpu_clock_calls - before;
  };
  EXPECT_EQ(one_call(1001, CallbackTimer::kWindow), 0u);      // long ago, not a 64th call
  EXPECT_EQ(one_call(1024, CallbackTimer::kWindow), 1u);      // every 64th call
  EXPECT_EQ(one_call(1001, CallbackTimer::kWindow - 1), 1u);  // a long call within the window
  auto* slow = p.add("a", "timer 1s");
  {
    peral::host::CallbackTimer t(slow, 0);  // first calls: CPU clock
    const auto end = Profiler::thread_cpu_ns() + 25'000'000;
    volatile double x = 0;
    while (Profiler::thread_cpu_ns() < end) x = x + 1.0;
  }
  {
    peral::host::CallbackTimer t(slow, 0);  // after a long call: CPU clock, the sleep is no CPU
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
  }
  EXPECT_EQ(slow->cpu_clock_calls, 2u);
  EXPECT_EQ(slow->since_long, 0u);
  EXPECT_GE(slow->cpu_ns, 25'000'000);
  EXPECT_LT(slow->cpu_ns, 25'000'000 + 40'000'000);  // the 60 ms sleep is not in it
  EXPECT_GE(slow->wall_ns, 85'000'000);
}

TEST(Profiler, HostReportsCallbacksTopicsAndWritesFiles) {
  auto dir =
      std::filesystem::temp_directory_path() / ("peral_profile_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  peral::host::HostConfig cfg;
  cfg.sim_clock = true;
  cfg.dds.enabled = false;
  cfg.plugin_path = {PERAL_PLUGIN_DIR};
  cfg.profile.enabled = true;
  cfg.profile.path = (dir / "p.json").string();
  cfg.components.push_back({"t", "talker", YAML::Load("{rate: 20}"), {}, 1});
  cfg.components.push_back({"l", "listener", YAML::Load("{}"), {}, 2});
  peral::host::Host h(cfg);
  h.configure();
  h.run_for(2.0);
  h.stop();
  auto r = h.profile();
  bool talker_timer = false, listener_sub = false;
  for (auto& c : r.callbacks) {
    if (c.component == "t" && c.callback.rfind("timer", 0) == 0) talker_timer = c.calls == 40;
    if (c.component == "l" && c.callback == "sub chatter") listener_sub = c.calls == 40;
  }
  EXPECT_TRUE(talker_timer);
  EXPECT_TRUE(listener_sub);
  bool chatter = false;
  for (auto& t : r.topics)
    if (t.topic == "chatter") chatter = t.published == 40 && t.delivered == 40 && t.dropped == 0;
  EXPECT_TRUE(chatter);
  std::ifstream f(dir / "p.json");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find("\"sub chatter\""), std::string::npos) << ss.str();
  std::string why;
  ASSERT_TRUE(peral::host::write_profile((dir / "p.csv").string(), r, &why)) << why;
  std::ifstream c(dir / "p.csv");
  std::string line;
  int rows = 0;
  while (std::getline(c, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 16) << line;
    ++rows;
  }
  EXPECT_GE(rows, 1 + 1 + 2 + 3 + 2);
  std::filesystem::remove_all(dir);
}
