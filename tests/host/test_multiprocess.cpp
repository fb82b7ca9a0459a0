// Real `peral run` processes exchanging typed messages over Fast DDS on loopback.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "process.hpp"

namespace fs = std::filesystem;

namespace {

fs::path tmp_dir() {
  static const auto d = fs::temp_directory_path() / ("peral_mp_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

int domain_for(int k) {
  return 20 + (::getpid() * 7 + k) % 200;
}

std::string write_config(const std::string& name, int domain, const std::string& components,
                         const std::string& dds = "true") {
  auto p = tmp_dir() / (name + ".yaml");
  std::ofstream(p) << "host: {name: " << name << ", domain_id: " << domain
                   << ", clock: system, dds: " << dds << "}\ncomponents:\n"
                   << components;
  return p.string();
}

// `peral run CONFIG [--for SECONDS]`, log next to the config.
pid_t spawn(const std::string& config, double seconds) {
  std::vector<std::string> args{std::string(PERAL_BIN_DIR) + "/peral", "run", config};
  if (seconds > 0) args.insert(args.end(), {"--for", std::to_string(seconds)});
  return peral::testing::spawn(args, tmp_dir() / (fs::path(config).stem().string() + ".log"));
}

using peral::testing::wait_exit;

std::vector<std::uint64_t> read_seqs(const fs::path& p) {
  std::vector<std::uint64_t> out;
  std::ifstream f(p);
  std::int64_t t;
  std::uint64_t s;
  while (f >> t >> s) out.push_back(s);
  return out;
}

void sleep_s(double s) {
  std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

}  // namespace

TEST(MultiProcess, TypedMessagesCrossProcessesExactlyOnce) {
  const int d = domain_for(1);
  auto out = tmp_dir() / "remote.txt";
  auto local = tmp_dir() / "local.txt";
  // Generous margins instead of tight timing: on a loaded 2-core machine discovery has taken
  // seconds, and a 3 s burst then reached the remote as 1 sample. The talker publishes 250
  // samples over 5 s of its 8 s run; the remote (alive longer) must see a gap-free tail ending
  // at the last one.
  auto b = spawn(
      write_config("b", d, "  - {name: rx, type: listener, params: {out: " + out.string() + "}}\n"),
      14.0);
  sleep_s(0.5);
  // The publishing process also has a local listener: it must get each sample once, not
  // once in-process and again over DDS.
  auto a = spawn(
      write_config("a", d,
                   "  - {name: tx, type: talker, params: {rate: 50, count: 250, size: 1000}}\n"
                   "  - {name: rx_local, type: listener, params: {out: " +
                       local.string() + "}}\n"),
      8.0);
  EXPECT_EQ(wait_exit(a), 0);
  EXPECT_EQ(wait_exit(b), 0);
  auto remote = read_seqs(out), loc = read_seqs(local);
  ASSERT_EQ(loc.size(), 250u);
  for (std::size_t i = 0; i < loc.size(); ++i) EXPECT_EQ(loc[i], i);
  // Remote: reliable and ordered once matched; discovery may cost the first samples.
  ASSERT_GE(remote.size(), 50u) << "of " << loc.size() << " published";
  EXPECT_EQ(std::set<std::uint64_t>(remote.begin(), remote.end()).size(), remote.size())
      << "duplicates";
  for (std::size_t i = 1; i < remote.size(); ++i) EXPECT_EQ(remote[i], remote[i - 1] + 1);
  EXPECT_EQ(remote.back(), 249u);
}

TEST(MultiProcess, LateJoinerGetsLatchedSample) {
  const int d = domain_for(2);
  auto out = tmp_dir() / "late.txt";
  auto a = spawn(
      write_config("latch_pub", d,
                   "  - {name: tx, type: talker, params: {rate: 20, count: 1, latched: true}}\n"),
      12.0);
  sleep_s(2.0);  // the only sample is long published before the subscriber exists
  auto b = spawn(write_config("latch_sub", d,
                              "  - {name: rx, type: listener, params: {latched: true, out: " +
                                  out.string() + "}}\n"),
                 8.0);  // discovery under load may take seconds
  EXPECT_EQ(wait_exit(b), 0);
  EXPECT_EQ(wait_exit(a), 0);
  auto got = read_seqs(out);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], 0u);
}

TEST(MultiProcess, SigtermRunsStopAndExitsZero) {
  auto out = tmp_dir() / "sigterm.txt";
  fs::remove(out);
  auto cfg = write_config("sig", domain_for(3),
                          "  - {name: tx, type: talker, params: {rate: 100}}\n"
                          "  - {name: rx, type: listener, params: {out: " +
                              out.string() + "}}\n");
  auto p = spawn(cfg, 0);
  sleep_s(1.5);
  ::kill(p, SIGTERM);
  EXPECT_EQ(wait_exit(p), 0);
  ASSERT_TRUE(fs::exists(out)) << "listener.stop() did not run";
  EXPECT_GT(read_seqs(out).size(), 20u);
}

namespace {
std::string run_capture(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  char buf[512];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  if (p) ::pclose(p);
  return out;
}
}  // namespace

TEST(MultiProcess, TopicsAndEchoSeeALiveSimClockHost) {
  const int d = domain_for(4);
  auto p = tmp_dir() / "paced.yaml";
  std::ofstream(p) << "host: {name: paced, domain_id: " << d
                   << ", clock: sim, pace: 1.0}\ncomponents:\n"
                   << "  - {name: tx, type: talker, params: {rate: 20}}\n";
  auto a = spawn(p.string(), 12.0);
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  // Discovery of both topics can take longer than one listing's wait on a loaded machine: list
  // again until both are seen (each listing waits 1.5 s; at most ~8 s of the host's 12).
  std::string topics;
  for (int i = 0; i < 5; ++i) {
    topics = run_capture(peral + " topics --domain " + std::to_string(d) + " --wait 1.5");
    if (topics.find("chatter") != std::string::npos && topics.find("clock") != std::string::npos)
      break;
  }
  EXPECT_NE(topics.find("chatter"), std::string::npos) << topics;
  EXPECT_NE(topics.find("peral::msg::dds_::Blob_"), std::string::npos) << topics;
  EXPECT_NE(topics.find("clock"), std::string::npos) << topics;  // sim time for other processes
  auto echo =
      run_capture(peral + " echo chatter --count 2 --timeout 5 --domain " + std::to_string(d));
  EXPECT_NE(echo.find("seq: "), std::string::npos) << echo;
  auto clock =
      run_capture(peral + " echo clock --count 1 --timeout 5 --domain " + std::to_string(d));
  EXPECT_NE(clock.find("clock: "), std::string::npos) << clock;
  EXPECT_EQ(wait_exit(a), 0);
}

TEST(MultiProcess, SharedMemoryOnlyTransportDelivers) {
  const int d = domain_for(5);
  auto out = tmp_dir() / "shm.txt";
  const std::string shm = "{udp: false}";
  // 320 kB samples at 20 Hz for 5 s of an 8 s run (under load, 50 Hz bursts of 3 s reached a
  // slow subscriber as 22 of 150: keep-last history overwrote what it had not yet taken).
  auto b = spawn(
      write_config("shm_sub", d,
                   "  - {name: rx, type: listener, params: {out: " + out.string() + "}}\n", shm),
      12.0);
  sleep_s(1.0);
  auto a = spawn(
      write_config("shm_pub", d,
                   "  - {name: tx, type: talker, params: {rate: 20, count: 100, size: 327680}}\n",
                   shm),
      8.0);
  EXPECT_EQ(wait_exit(a), 0);
  EXPECT_EQ(wait_exit(b), 0);
  auto got = read_seqs(out);
  ASSERT_GE(got.size(), 30u) << "of 100";  // reliable, after discovery
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_EQ(got[i], got[i - 1] + 1);
}
