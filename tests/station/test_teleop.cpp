// Teleop from the browser view only with --teleop: without it the page's drive endpoint answers
// 403; with it a POST becomes cmd/manual on DDS (seen by `peral echo` in another process), and
// out-of-range or malformed commands get 400.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <thread>

#include "http_client.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using peral::testing::http;
using peral::testing::slurp;
using peral::testing::spawn;
using peral::testing::wait_exit;

namespace {
int port_of(const fs::path& log) {
  for (int i = 0; i < 120; ++i) {
    std::smatch m;
    std::string s = slurp(log);
    static const std::regex re("station view on http://127\\.0\\.0\\.1:([0-9]+)/");
    if (std::regex_search(s, m, re)) return std::stoi(m[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  return 0;
}
std::string post(int port, const std::string& query) {
  return http(port, "POST /api/teleop?" + query +
                        " HTTP/1.1\r\nHost: s\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
}
}  // namespace

TEST(Teleop, OnlyWithTheFlagAndBounded) {
  if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_station.so"))
    GTEST_SKIP() << "station plugin not built";
  auto dir = fs::temp_directory_path() / ("peral_teleop_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  const std::string domain = std::to_string(50 + ::getpid() % 150);

  pid_t off =
      spawn({peral, "station", "--domain", domain, "--port", "0", "--map-out", "", "--for", "60"},
            dir / "off.log");
  int p = port_of(dir / "off.log");
  ASSERT_GT(p, 0) << slurp(dir / "off.log");
  EXPECT_NE(post(p, "v=0.1&w=0").find("HTTP/1.1 403"), std::string::npos);
  ::kill(off, SIGINT);
  wait_exit(off);

  pid_t on = spawn({peral, "station", "--teleop", "--domain", domain, "--port", "0", "--map-out",
                    "", "--for", "90"},
                   dir / "on.log");
  p = port_of(dir / "on.log");
  ASSERT_GT(p, 0) << slurp(dir / "on.log");
  EXPECT_NE(post(p, "v=9&w=0").find("HTTP/1.1 400"), std::string::npos) << "beyond teleop_max_v";
  EXPECT_NE(post(p, "v=abc&w=0").find("HTTP/1.1 400"), std::string::npos);
  EXPECT_NE(post(p, "w=0").find("HTTP/1.1 400"), std::string::npos);
  pid_t echo =
      spawn({peral, "echo", "cmd/manual", "--domain", domain, "--count", "1", "--timeout", "40"},
            dir / "echo.log");
  // Keep "holding the key" until the echo process has seen a command.
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 600 && done == 0; ++i) {
    EXPECT_NE(post(p, "v=0.2&w=-0.5").find("HTTP/1.1 204"), std::string::npos);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    done = ::waitpid(echo, &status, WNOHANG);
  }
  if (done == 0) {
    ::kill(echo, SIGINT);
    wait_exit(echo);
  }
  ::kill(on, SIGINT);
  wait_exit(on);
  auto e = slurp(dir / "echo.log");
  EXPECT_TRUE(done == echo && WIFEXITED(status) && WEXITSTATUS(status) == 0) << e;
  EXPECT_NE(e.find("---"), std::string::npos) << e;
  fs::remove_all(dir);
}
