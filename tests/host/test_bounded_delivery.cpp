// Bounded in-process delivery (issue 13): each subscription keeps at most its QoS depth of
// samples waiting (keep-last drops the oldest, counted per topic), timers do not pile up, and
// subscribing while another thread delivers is safe.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <thread>

#include "mailbox.hpp"
#include "peral/host/host.hpp"
#include "peral/msgs.hpp"
#include "slot.hpp"
#include "topic_registry.hpp"

using peral::Qos;
using peral::host::Job;
using peral::host::Mailbox;

TEST(Mailbox, KeepLastDropsTheOldestOfThatQueueOnly) {
  Mailbox box;
  std::vector<int> ran;
  int a = 0, b = 0;  // two queue keys
  auto job = [&](int id, const void* key, std::size_t depth) {
    return Job{[&ran, id] { ran.push_back(id); }, nullptr, 0, key, depth};
  };
  EXPECT_FALSE(box.post(job(1, &a, 2)));
  EXPECT_FALSE(box.post(job(2, &b, 2)));
  EXPECT_FALSE(box.post(job(3, &a, 2)));
  EXPECT_FALSE(box.post(job(4, nullptr, 0)));  // unbounded (start/stop/host work)
  EXPECT_TRUE(box.post(job(5, &a, 2)));        // a has 2 waiting: 1 goes
  EXPECT_TRUE(box.post(job(6, &a, 2)));        // then 3
  EXPECT_EQ(box.size(), 4u);
  Job j;
  while (box.try_pop(j)) j.fn();
  EXPECT_EQ(ran, (std::vector<int>{2, 4, 5, 6}));  // post order kept for what stays
  // Popping frees the queue's places again.
  EXPECT_FALSE(box.post(job(7, &a, 2)));
  EXPECT_FALSE(box.post(job(8, &a, 2)));
  EXPECT_TRUE(box.post(job(9, &a, 2)));
}

TEST(Mailbox, DroppedJobReleasesItsMessageAtOnce) {
  Mailbox box;
  int key = 0;
  auto msg = std::make_shared<int>(1);
  std::weak_ptr<int> seen = msg;
  box.post(Job{[m = std::move(msg)] {}, nullptr, 0, &key, 1});
  box.post(Job{[] {}, nullptr, 0, &key, 1});
  EXPECT_TRUE(seen.expired());  // memory of a dropped sample is not held until the consumer runs
}

TEST(TopicRegistry, DeliveryHonoursEachSubscriptionsDepth) {
  peral::host::TopicRegistry r;
  peral::host::Slot shallow, deep;
  std::vector<std::uint64_t> got;
  auto cb = std::make_shared<const peral::detail::ErasedCallback>(
      [&](const std::shared_ptr<const void>& m) {
        got.push_back(std::static_pointer_cast<const peral::msg::Blob>(m)->seq());
      });
  auto& t = r.entry("lidar/points", peral::type_ops<peral::msg::Blob>(), Qos::sensor(2), "a");
  t.add_subscriber({&shallow, cb, nullptr, 2});
  t.add_subscriber({&deep, cb, nullptr, 10});
  for (std::uint64_t i = 0; i < 6; ++i) {
    peral::msg::Blob b;
    b.seq(i);
    peral::host::TopicRegistry::deliver(t, std::make_shared<const peral::msg::Blob>(b));
  }
  EXPECT_EQ(shallow.box.size(), 2u);
  EXPECT_EQ(deep.box.size(), 6u);
  EXPECT_EQ(t.dropped.load(), 4u);
  Job j;
  while (shallow.box.try_pop(j)) j.fn();
  EXPECT_EQ(got, (std::vector<std::uint64_t>{4, 5}));  // keep-last: the newest stay
}

// The subscriber list used to be read without its lock while subscribe_external appended
// (a data race TSan reports; a reallocation under a delivering thread is a use-after-free).
TEST(BoundedDelivery, SubscribingWhileAnotherThreadDeliversIsSafe) {
  peral::host::HostConfig cfg;
  cfg.dds.enabled = false;
  cfg.plugin_path = {PERAL_PLUGIN_DIR};
  peral::host::Host h(cfg);
  h.configure();
  const auto& ops = peral::type_ops<peral::msg::Blob>();
  std::atomic<bool> done{false};
  std::atomic<int> calls{0};
  std::atomic<std::uint64_t> sent{0};
  std::thread pub([&] {
    auto m = std::make_shared<const peral::msg::Blob>();
    while (!done) h.publish_external("x", ops, Qos::sensor(1), m), ++sent;
  });
  // Wait (condition, generous timeout) until the publisher is delivering, subscribe meanwhile,
  // and let it deliver more after the last subscription.
  auto wait_sent = [&](std::uint64_t n) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (sent < n && std::chrono::steady_clock::now() < until) std::this_thread::yield();
  };
  wait_sent(100);
  for (int i = 0; i < 300; ++i)
    h.subscribe_external("x", ops, Qos::sensor(1),
                         [&](const std::shared_ptr<const void>&) { ++calls; });
  wait_sent(sent + 100);
  done = true;
  pub.join();
  h.spin();  // system clock: nothing runs; the queues stay bounded
  const auto counters = h.topic_counters();
  auto it =
      std::find_if(counters.begin(), counters.end(), [](const auto& c) { return c.topic == "x"; });
  ASSERT_NE(it, counters.end());
  EXPECT_GE(it->published, 200u);
  EXPECT_EQ(calls.load(), 0);  // nothing ran (no executor), and every subscriber holds at most 1
}

namespace {

struct SlowRun {
  std::uint64_t published{0}, delivered{0}, dropped{0};
  int max_live{0};          ///< most samples alive at once (queued, in the callback or just made)
  double max_latency_s{0};  ///< publish -> callback start
  long rss_growth_kb{0};    ///< resident memory after the run minus after the first seconds
};

long rss_kb() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, rss = 0;
  f >> pages >> rss;
  return rss * (::sysconf(_SC_PAGESIZE) / 1024);
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// A MID360-sized cloud (20,000 points x 16 bytes) at 10 Hz on lidar/points, to a subscriber
// that needs `work_s` per sample (3x too slow), for `seconds`.
SlowRun slow_subscriber(double seconds, int depth, double work_s) {
  peral::host::HostConfig cfg;
  cfg.dds.enabled = false;
  cfg.plugin_path = {PERAL_PLUGIN_DIR};
  peral::host::Host h(cfg);
  h.configure();
  const auto& ops = peral::type_ops<sensor_msgs::msg::PointCloud2>();
  std::atomic<int> live{0}, max_live{0};
  std::atomic<std::int64_t> max_latency_ns{0};
  h.subscribe_external(
      "lidar/points", ops, Qos::sensor(depth), [&](const std::shared_ptr<const void>& m) {
        const auto& c = *std::static_pointer_cast<const sensor_msgs::msg::PointCloud2>(m);
        const std::int64_t sent =
            static_cast<std::int64_t>(c.header().stamp().sec()) * 1'000'000'000 +
            c.header().stamp().nanosec();
        const std::int64_t lat = steady_ns() - sent;
        std::int64_t prev = max_latency_ns.load();
        while (lat > prev && !max_latency_ns.compare_exchange_weak(prev, lat)) {}
        std::this_thread::sleep_for(
            std::chrono::duration<double>(work_s));  // the deliberately slow subscriber
      });
  SlowRun out;
  std::thread host_thread([&] { h.run_for(seconds + 3.0 + depth * work_s); });
  const auto t0 = std::chrono::steady_clock::now();
  long rss_start = 0;
  const int frames = static_cast<int>(seconds * 10);
  for (int i = 0; i < frames; ++i) {
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(100 * i));  // the 10 Hz sensor
    if (i == 30) rss_start = rss_kb();
    auto* c = new sensor_msgs::msg::PointCloud2();
    const std::int64_t now = steady_ns();
    c->header().stamp().sec(static_cast<std::int32_t>(now / 1'000'000'000));
    c->header().stamp().nanosec(static_cast<std::uint32_t>(now % 1'000'000'000));
    c->width(20000), c->height(1), c->point_step(16), c->row_step(16 * 20000);
    c->data().assign(16 * 20000, static_cast<std::uint8_t>(i));
    const int n = ++live;
    int prev = max_live.load();
    while (n > prev && !max_live.compare_exchange_weak(prev, n)) {}
    std::shared_ptr<const sensor_msgs::msg::PointCloud2> sp(
        c, [&live](const sensor_msgs::msg::PointCloud2* p) {
          --live;
          delete p;
        });
    h.publish_external("lidar/points", ops, Qos::sensor(depth), sp);
  }
  host_thread.join();
  out.rss_growth_kb = rss_kb() - rss_start;
  for (const auto& c : h.topic_counters())
    if (c.topic == "lidar/points")
      out.published = c.published, out.delivered = c.delivered, out.dropped = c.dropped;
  out.max_live = max_live.load();
  out.max_latency_s = static_cast<double>(max_latency_ns.load()) * 1e-9;
  return out;
}

void expect_bounded(const SlowRun& r, double seconds, int depth, double work_s) {
  const auto frames = static_cast<std::uint64_t>(seconds * 10);
  EXPECT_EQ(r.published, frames);
  // Samples alive at once: the waiting ones, the one in the callback, the one being published.
  EXPECT_LE(r.max_live, depth + 2) << "backlog grew";
  // Latency: at most `depth` samples wait ahead of a new one, each taking work_s (+ load slack).
  EXPECT_LT(r.max_latency_s, (depth + 1) * work_s + 1.5) << "latency grew";
  // Everything published was either run or dropped (what was left waiting at the end <= depth).
  EXPECT_LE(r.delivered + r.dropped, r.published);
  EXPECT_LE(r.published - (r.delivered + r.dropped), static_cast<std::uint64_t>(depth));
  EXPECT_GT(r.dropped, frames / 3) << "a 3x too slow subscriber must lose samples";
  std::cout << "slow subscriber " << seconds << " s: published " << r.published << ", delivered "
            << r.delivered << ", dropped " << r.dropped << ", max alive " << r.max_live
            << ", max latency " << r.max_latency_s << " s, RSS growth " << r.rss_growth_kb
            << " kB\n";
}

}  // namespace

TEST(BoundedDelivery, SlowSubscriberOnLidarPointsKeepsMemoryAndLatencyBounded) {
  const double seconds = 12, work = 0.3;
  const int depth = 5;
  const auto r = slow_subscriber(seconds, depth, work);
  expect_bounded(r, seconds, depth, work);
}

// The 60 s version (not in ctest's default run):
//   build/bin/host_tests --gtest_also_run_disabled_tests
//   --gtest_filter='BoundedDelivery.DISABLED_*'
TEST(BoundedDelivery, DISABLED_SlowSubscriberOnLidarPoints60s) {
  const double seconds = 60, work = 0.3;
  const int depth = 5;
  const auto r = slow_subscriber(seconds, depth, work);
  expect_bounded(r, seconds, depth, work);
  // Live samples are bounded (above); resident memory after the first 3 s stays within a few
  // samples' worth (an unbounded queue would hold ~400 x 320 kB = 128 MB here).
  EXPECT_LT(r.rss_growth_kb, 32 * 1024);
}
