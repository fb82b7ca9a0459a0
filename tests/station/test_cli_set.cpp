// `--set host.KEY=VALUE` on the command line of run, check, station, topics and echo: it reaches
// the host (a talker moved to another domain by --set is found there by echo, itself moved by
// --set), and a bad value is exit 2 with a message naming the --set and the key.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace fs = std::filesystem;
using peral::testing::slurp;
using peral::testing::spawn;
using peral::testing::wait_exit;

namespace {

struct CliSet : ::testing::Test {
  void SetUp() override {
    dir = fs::temp_directory_path() / ("peral_cli_set_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "talker.yaml")
        << "host: {name: talker, domain_id: 0, clock: system}\n"
           "components:\n  - {name: tx, type: talker, params: {rate: 20, topic: chatter}}\n";
  }
  void TearDown() override { fs::remove_all(dir); }
  // Exit code of `peral ARGS...`; its output in `out`.
  int peral(const std::vector<std::string>& args, std::string& out) {
    std::vector<std::string> argv{std::string(PERAL_BIN_DIR) + "/peral"};
    argv.insert(argv.end(), args.begin(), args.end());
    const int rc = wait_exit(spawn(argv, dir / "out.log"));
    out = slurp(dir / "out.log");
    return rc;
  }
  fs::path dir;
};

}  // namespace

TEST_F(CliSet, BadHostValuesAreExit2NamingTheSet) {
  if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_talker.so"))
    GTEST_SKIP() << "talker plugin not built";
  const std::string f = (dir / "talker.yaml").string();
  std::string out;
  EXPECT_EQ(peral({"run", f, "--for", "1", "--set", "host.pace=fast"}, out), 2) << out;
  EXPECT_NE(out.find("--set host.pace=fast: host.pace: expected double, got 'fast'"),
            std::string::npos)
      << out;
  EXPECT_EQ(peral({"check", f, "--set", "host.domain_id=300"}, out), 2) << out;
  EXPECT_NE(out.find("--set host.domain_id=300: host.domain_id: must be in 0..232"),
            std::string::npos)
      << out;
  EXPECT_EQ(peral({"station", "--for", "1", "--port", "0", "--set", "host.pase=1"}, out), 2) << out;
  EXPECT_NE(out.find("--set host.pase=1: host.pase: unknown key (did you mean 'pace'?)"),
            std::string::npos)
      << out;
  EXPECT_EQ(peral({"topics", "--wait", "0.1", "--set", "host.dds.udp=maybe"}, out), 2) << out;
  EXPECT_NE(out.find("--set host.dds.udp=maybe: host.dds.udp: expected bool"), std::string::npos)
      << out;
  // The set is the file's value: check reports it.
  EXPECT_EQ(peral({"check", f, "--set", "host.domain_id=9"}, out), 0) << out;
  EXPECT_NE(out.find("domain 9"), std::string::npos) << out;
}

TEST_F(CliSet, HostSetsReachRunAndEcho) {
  if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_talker.so"))
    GTEST_SKIP() << "talker plugin not built";
  const std::string domain = std::to_string(40 + ::getpid() % 180);
  const std::string peral_bin = std::string(PERAL_BIN_DIR) + "/peral";
  // The file says domain 0; the talker runs on `domain`, shared memory only, both by --set.
  pid_t talker = spawn({peral_bin, "run", (dir / "talker.yaml").string(), "--for", "60", "--set",
                        "host.domain_id=" + domain, "--set", "host.dds.udp=false"},
                       dir / "talker.log");
  std::string out;
  const int rc = peral({"echo", "chatter", "--count", "3", "--timeout", "30", "--set",
                        "host.domain_id=" + domain, "--set", "host.dds={udp: false}"},
                       out);
  ::kill(talker, SIGINT);
  EXPECT_EQ(wait_exit(talker), 0) << slurp(dir / "talker.log");
  EXPECT_EQ(rc, 0) << out << slurp(dir / "talker.log");
  EXPECT_NE(out.find("seq:"), std::string::npos) << out;
}
