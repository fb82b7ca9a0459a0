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

struct Proc {
  pid_t pid;
  fs::path log;  ///< its stdout + stderr
};

// `peral run CONFIG [--for SECONDS]`, log next to the config.
Proc spawn(const std::string& config, double seconds) {
  std::vector<std::string> args{std::string(PERAL_BIN_DIR) + "/peral", "run", config};
  if (seconds > 0) args.insert(args.end(), {"--for", std::to_string(seconds)});
  const auto log = tmp_dir() / (fs::path(config).stem().string() + ".log");
  return {peral::testing::spawn(args, log), log};
}

int wait_exit(const Proc& p) {
  return peral::testing::wait_exit(p.pid);
}

bool exited(pid_t pid) {  // without reaping it: wait_exit still gets the status
  siginfo_t info{};
  return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == pid;
}

// Waits until the process's log holds `needle`: a condition, polled, instead of a fixed sleep.
// False after `timeout_s` or once the process has exited without printing it.
bool wait_for_line(const Proc& p, const std::string& needle, double timeout_s = 60.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const bool gone = exited(p.pid);  // checked before reading: its last words are in the log
    if (peral::testing::slurp(p.log).find(needle) != std::string::npos) return true;
    if (gone || std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// `peral run` prints this on stderr once every component has started (cmd_host.cpp).
constexpr const char* kRunning = "peral: running ";

std::vector<std::uint64_t> read_seqs(const fs::path& p) {
  std::vector<std::uint64_t> out;
  std::ifstream f(p);
  std::int64_t t;
  std::uint64_t s;
  while (f >> t >> s) out.push_back(s);
  return out;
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
  EXPECT_TRUE(wait_for_line(b, kRunning)) << peral::testing::slurp(b.log);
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
  // The only sample is published before the subscriber exists.
  EXPECT_TRUE(wait_for_line(a, "published all 1 samples")) << peral::testing::slurp(a.log);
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
                          "  - {name: tx, type: talker, params: {rate: 50, count: 30}}\n"
                          "  - {name: rx, type: listener, params: {out: " +
                              out.string() + "}}\n");
  auto p = spawn(cfg, 0);  // runs until a signal
  EXPECT_TRUE(wait_for_line(p, "published all 30 samples")) << peral::testing::slurp(p.log);
  ::kill(p.pid, SIGTERM);
  EXPECT_EQ(wait_exit(p), 0) << peral::testing::slurp(p.log);
  ASSERT_TRUE(fs::exists(out)) << "listener.stop() did not run";
  // In-process, reliable keep-last 10: all 30 unless the listener fell 10 samples (200 ms)
  // behind; the newest may still wait in its queue when the signal stops the host.
  const auto got = read_seqs(out);
  EXPECT_GE(got.size(), 20u);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_GT(got[i], got[i - 1]);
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
  auto a = spawn(p.string(), 0);  // until the signal at the end: each client below is a
                                  // process whose start-up alone took seconds under TSan
  EXPECT_TRUE(wait_for_line(a, kRunning)) << peral::testing::slurp(a.log);
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  const std::string dom = " --domain " + std::to_string(d);
  // Discovery of both topics can take longer than one listing's wait on a loaded machine: list
  // again until both are seen (each listing waits 1.5 s), for at most 60 s.
  std::string topics;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    topics = run_capture(peral + " topics --wait 1.5" + dom);
    if (topics.find("chatter") != std::string::npos && topics.find("clock") != std::string::npos)
      break;
  }
  EXPECT_NE(topics.find("chatter"), std::string::npos) << topics;
  EXPECT_NE(topics.find("peral::msg::dds_::Blob_"), std::string::npos) << topics;
  EXPECT_NE(topics.find("clock"), std::string::npos) << topics;  // sim time for other processes
  // --timeout 30 bounds discovery and samples together; under TSan start-up and discovery have
  // taken long, so try again (each returns as soon as its samples arrived) for at most 60 s.
  const auto echo_until = [&](const std::string& args, const std::string& want) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
      out = run_capture(peral + " echo " + args + " --timeout 30" + dom);
      if (out.find(want) != std::string::npos) break;
    }
    return out;
  };
  auto echo = echo_until("chatter --count 2", "seq: ");
  EXPECT_NE(echo.find("seq: "), std::string::npos) << echo;
  auto clock = echo_until("clock --count 1", "clock: ");
  EXPECT_NE(clock.find("clock: "), std::string::npos) << clock;
  ::kill(a.pid, SIGTERM);
  EXPECT_EQ(wait_exit(a), 0) << peral::testing::slurp(a.log);
}

// Issue 13: `peral echo` looked for a publisher for a fixed 5 s whatever --timeout said. A
// publisher that appears after those 5 s (a robot still booting) is found within --timeout, and
// without a publisher echo gives up when --timeout says.
TEST(MultiProcess, EchoDiscoveryHonoursTimeout) {
  const int d = domain_for(6);
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  const auto log = tmp_dir() / "echo_late.log";
  Proc echo{peral::testing::spawn({peral, "echo", "chatter", "--count", "1", "--timeout", "120",
                                   "--domain", std::to_string(d)},
                                  log),
            log};
  ASSERT_TRUE(wait_for_line(echo, "waiting for a publisher of 'chatter'"))
      << peral::testing::slurp(log);
  EXPECT_NE(peral::testing::slurp(log).find("up to 120 s"), std::string::npos);
  // The scenario itself, not a wait for a condition: no publisher for longer than the old 5 s.
  std::this_thread::sleep_for(std::chrono::seconds(6));
  EXPECT_FALSE(exited(echo.pid)) << peral::testing::slurp(log);
  auto talker = spawn(
      write_config("echo_talker", d, "  - {name: tx, type: talker, params: {rate: 20}}\n"), 0);
  EXPECT_EQ(wait_exit(echo), 0) << peral::testing::slurp(log);
  EXPECT_NE(peral::testing::slurp(log).find("seq: "), std::string::npos)
      << peral::testing::slurp(log);
  ::kill(talker.pid, SIGTERM);
  EXPECT_EQ(wait_exit(talker), 0) << peral::testing::slurp(talker.log);

  const std::string out = run_capture("(" + peral + " echo nobody --timeout 1 --domain " +
                                      std::to_string(domain_for(7)) + " 2>&1; echo rc=$?)");
  EXPECT_NE(out.find("no publisher of topic 'nobody'"), std::string::npos) << out;
  EXPECT_NE(out.find("within 1 s"), std::string::npos) << out;
  EXPECT_NE(out.find("rc=1"), std::string::npos) << out;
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
  EXPECT_TRUE(wait_for_line(b, kRunning)) << peral::testing::slurp(b.log);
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
