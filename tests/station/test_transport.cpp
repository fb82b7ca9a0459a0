// `peral topics` and `peral echo` see a host whatever its transports: UDP + shared memory (the
// default), shared memory only (udp: false) and UDP only (shared_memory: false). Loopback only
// (PERAL_LOCALHOST_ONLY=1, set for every ctest).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "process.hpp"

namespace fs = std::filesystem;
using peral::testing::slurp;
using peral::testing::spawn;
using peral::testing::wait_exit;

class Transport : public ::testing::TestWithParam<const char*> {};

TEST_P(Transport, TopicsAndEchoSeeTheHost) {
  if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_talker.so"))
    GTEST_SKIP() << "talker plugin not built";
  const std::string variant = GetParam();
  auto dir =
      fs::temp_directory_path() / ("peral_transport_" + std::to_string(::getpid()) + "_" + variant);
  fs::create_directories(dir);
  const int domain = 40 + (::getpid() + static_cast<int>(variant.size()) * 13) % 180;
  std::string dds = variant == "default"    ? "true"
                    : variant == "shm_only" ? "{udp: false}"
                                            : "{shared_memory: false}";
  std::ofstream(dir / "talker.yaml")
      << "host: {name: talker, domain_id: " << domain << ", clock: system, dds: " << dds
      << "}\ncomponents:\n  - {name: tx, type: talker, params: {rate: 20, topic: chatter}}\n";
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  pid_t talker =
      spawn({peral, "run", (dir / "talker.yaml").string(), "--for", "25"}, dir / "talker.log");
  int rc = wait_exit(spawn({peral, "topics", "--domain", std::to_string(domain), "--wait", "3"},
                           dir / "topics.log"));
  auto topics = slurp(dir / "topics.log");
  int echo_rc = wait_exit(spawn({peral, "echo", "chatter", "--domain", std::to_string(domain),
                                 "--count", "3", "--timeout", "15"},
                                dir / "echo.log"));
  ::kill(talker, SIGINT);
  wait_exit(talker);
  EXPECT_EQ(rc, 0) << topics;
  EXPECT_NE(topics.find("chatter"), std::string::npos) << variant << ":\n"
                                                       << topics << slurp(dir / "talker.log");
  EXPECT_EQ(echo_rc, 0) << variant << ":\n" << slurp(dir / "echo.log");
  EXPECT_NE(slurp(dir / "echo.log").find("seq:"), std::string::npos);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Dds, Transport, ::testing::Values("default", "shm_only", "udp_only"));
