// Delivery latency, publish -> subscriber callback, in-process (zero-copy through the host) and
// between two processes over Fast DDS (shared memory transport), for 1 kB and 320 kB messages.
// Prints p50/p99 in microseconds. Run: build/bin/bench_delivery
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "peral/convert.hpp"
#include "peral/host/dds_bridge.hpp"
#include "peral/host/host.hpp"
#include "peral/msgs.hpp"
#include "peral/util/process.hpp"

using namespace peral;

namespace {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool g_shm_only = false;

host::HostConfig cfg(bool dds, int domain) {
  host::HostConfig c;
  c.dds.enabled = dds;
  c.dds.udp = !g_shm_only;
  c.domain_id = domain;
  c.plugin_path = {};
  return c;
}

std::pair<double, double> pct(std::vector<double> v) {
  if (v.empty()) return {-1, -1};
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 99 / 100)]};
}

std::shared_ptr<const msg::Blob> blob(std::size_t bytes, std::uint64_t seq) {
  auto b = std::make_shared<msg::Blob>();
  b->seq(seq);
  b->data(std::vector<std::uint8_t>(bytes, 7));
  b->header().stamp(to_msg(Time{wall_ns()}));
  return b;
}

std::vector<double> in_process(std::size_t bytes, int n) {
  host::Host h(cfg(false, 0));
  h.configure();
  std::vector<double> lat;
  std::atomic<int> got{0};
  h.subscribe_external(
      "bench", type_ops<msg::Blob>(), Qos::sensor(), [&](const std::shared_ptr<const void>& m) {
        lat.push_back(
            static_cast<double>(
                wall_ns() - from_msg(static_cast<const msg::Blob*>(m.get())->header().stamp()).ns) *
            1e-3);
        ++got;
      });
  std::thread runner([&] { h.run_for(0.2 + n * 0.002 + 1.0); });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  for (int i = 0; i < n; ++i) {
    auto b = blob(bytes, i);  // built before the stamp matters: re-stamp just before publishing
    const_cast<msg::Blob&>(*b).header().stamp(to_msg(Time{wall_ns()}));
    h.publish_external("bench", type_ops<msg::Blob>(), Qos::sensor(), b);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  runner.join();
  return lat;
}

// Subscriber side, run as a separate process (exec, not a bare fork: Fast DDS threads do not
// survive fork).
int subscriber_main(int domain, const std::string& file, double seconds, bool shm_only) {
  g_shm_only = shm_only;
  host::Host h(cfg(true, domain));
  h.configure();
  std::vector<double> lat;
  h.subscribe_external(
      "bench", type_ops<msg::Blob>(), Qos::state(100), [&](const std::shared_ptr<const void>& m) {
        lat.push_back(
            static_cast<double>(
                wall_ns() - from_msg(static_cast<const msg::Blob*>(m.get())->header().stamp()).ns) *
            1e-3);
      });
  h.run_for(seconds);
  std::ofstream f(file);
  for (double l : lat) f << l << "\n";
  return 0;
}

std::string g_self;

std::vector<double> inter_process(std::size_t bytes, int n, int domain) {
  auto file = "/tmp/peral_bench_" + std::to_string(::getpid()) + ".txt";
  const auto d = std::to_string(domain),
             secs = std::to_string(3.0 + n * (bytes > 4096 ? 0.06 : 0.01));
  util::SpawnOptions so;
  so.args = {g_self, "--subscriber", d, file, secs, g_shm_only ? "shm" : "udp"};
  const pid_t child = util::spawn_process(so);
  {
    host::Host h(cfg(true, domain));
    h.configure();
    h.publish_external("bench", type_ops<msg::Blob>(), Qos::state(100),
                       blob(bytes, 0));  // creates the writer
    auto t0 = std::chrono::steady_clock::now();
    while (h.dds()->remote_readers("bench") == 0 &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    for (int i = 1; i <= n; ++i) {
      h.publish_external("bench", type_ops<msg::Blob>(), Qos::state(100), blob(bytes, i));
      std::this_thread::sleep_for(
          std::chrono::milliseconds(bytes > 4096 ? 50 : 5));  // ~10 Hz for clouds, like the LiDAR
    }
  }
  util::wait_exit(child);
  std::vector<double> lat;
  std::ifstream f(file);
  double x;
  while (f >> x) lat.push_back(x);
  std::remove(file.c_str());
  if (!lat.empty()) lat.erase(lat.begin());  // the writer-creating warm-up sample
  return lat;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 6 && std::string(argv[1]) == "--subscriber")
    return subscriber_main(std::atoi(argv[2]), argv[3], std::atof(argv[4]),
                           std::string(argv[5]) == "shm");
  g_self = "/proc/self/exe";
  {
    char buf[4096];
    auto len = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
    if (len > 0) g_self.assign(buf, static_cast<std::size_t>(len));
  }
  const int n = 500;
  const int domain = 150 + ::getpid() % 50;
  std::printf("%-14s %-9s %10s %10s %8s\n", "path", "size", "p50 [us]", "p99 [us]", "samples");
  for (std::size_t bytes : {std::size_t{1024}, std::size_t{320 * 1024}}) {
    auto [p50, p99] = pct(in_process(bytes, n));
    std::printf("%-14s %-9s %10.1f %10.1f %8d\n", "in-process", bytes == 1024 ? "1 kB" : "320 kB",
                p50, p99, n);
  }
  int k = 0;
  for (bool shm_only : {false, true}) {
    g_shm_only = shm_only;
    for (std::size_t bytes : {std::size_t{1024}, std::size_t{320 * 1024}}) {
      auto lat = inter_process(bytes, bytes > 4096 ? 100 : 300, domain + k++);
      auto [p50, p99] = pct(lat);
      std::printf("%-14s %-9s %10.1f %10.1f %8zu\n", shm_only ? "DDS shm-only" : "DDS udp+shm",
                  bytes == 1024 ? "1 kB" : "320 kB", p50, p99, lat.size());
    }
  }
  return 0;
}
