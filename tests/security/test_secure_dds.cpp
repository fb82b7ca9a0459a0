// DDS Security between real processes on loopback (every ctest has PERAL_LOCALHOST_ONLY=1): a robot
// (the controller, driving its wheels at 100 Hz) runs with its `robot` identity.
//   - a `station` identity receives its telemetry (drive/wheels);
//   - a participant without credentials receives nothing, and its cmd/manual does not reach the
//     controller (it never switches to manual), while the `teleop` identity's does;
//   - `station` asking to publish cmd/manual is refused at start (exit 2, names its permissions);
//   - a tampered permissions file stops `peral run` at start (exit 2, names the file);
//   - the secured page answers 401 without its token.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <thread>

#include "peral/security/keystore.hpp"
#include "http_client.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using peral::testing::http;
using peral::testing::slurp;
using peral::testing::spawn;
using peral::testing::wait_exit;

namespace {

const std::string kPeral = std::string(PERAL_BIN_DIR) + "/peral";

// Polls `cond` every 100 ms until it holds or `seconds` pass.
bool wait_for(const std::function<bool()>& cond, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return cond();
}

std::string post_teleop(int port, const std::string& token) {
  return http(port, "POST /api/teleop?v=0.3&w=0" + (token.empty() ? "" : "&token=" + token) +
                        " HTTP/1.1\r\nHost: s\r\nContent-Length: 0\r\nConnection: close\r\n\r\n");
}

// Port and token of a station from its log line "station view on http://127.0.0.1:PORT/?token=T".
bool station_link(const fs::path& log, int& port, std::string& token) {
  static const std::regex re(
      "station view on http://127\\.0\\.0\\.1:([0-9]+)/(\\?token=([0-9a-f]+))?");
  std::smatch m;
  std::string s = slurp(log);
  if (!std::regex_search(s, m, re)) return false;
  port = std::stoi(m[1]);
  token = m[3];
  return true;
}

struct Proc {
  pid_t pid{-1};
  ~Proc() { stop(); }
  void stop() {
    if (pid > 0) {
      ::kill(pid, SIGINT);
      wait_exit(pid);
      pid = -1;
    }
  }
};

class SecureDds : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_controller.so") ||
        !fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_station.so"))
      GTEST_SKIP() << "controller or station plugin not built";
    dir_ = fs::temp_directory_path() / ("peral_secure_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ks_ = (dir_ / "ks").string();
    peral::security::KeystoreOptions o;
    o.dir = ks_;
    o.days = 1;
    peral::security::init_keystore(o);
    domain_ = std::to_string(40 + ::getpid() % 150);
    // The controller alone: 100 Hz drive/wheels; cmd/manual drives it even without odometry.
    std::ofstream(dir_ / "robot.yaml")
        << "host: {name: robot, domain_id: " << domain_
        << ", clock: system}\n"
           "components:\n"
           "  - {name: controller, type: controller, params: {manual_ignores_odometry: true, "
           "watch_components: []}}\n";
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  fs::path dir_;
  std::string ks_, domain_;
};

}  // namespace

TEST_F(SecureDds, OnlyAuthenticatedAndPermittedParticipantsTakePart) {
  Proc robot{spawn({kPeral, "run", (dir_ / "robot.yaml").string(), "--secure", ks_, "--for", "240"},
                   dir_ / "robot.log")};

  // 1. The station identity receives telemetry.
  Proc echo{spawn({kPeral, "echo", "drive/wheels", "--secure", ks_, "--domain", domain_, "--count",
                   "3", "--timeout", "120"},
                  dir_ / "echo_secure.log")};
  EXPECT_EQ(wait_exit(echo.pid), 0) << slurp(dir_ / "echo_secure.log") << "\n--- robot\n"
                                    << slurp(dir_ / "robot.log");
  echo.pid = -1;
  EXPECT_NE(slurp(dir_ / "echo_secure.log").find("---"), std::string::npos);

  // 2. Without credentials: nothing discovered, nothing received (the secure echo above shows
  // the robot is publishing and discoverable to whoever may see it).
  Proc open_echo{spawn(
      {kPeral, "echo", "drive/wheels", "--domain", domain_, "--count", "1", "--timeout", "10"},
      dir_ / "echo_open.log")};
  EXPECT_EQ(wait_exit(open_echo.pid), 1) << slurp(dir_ / "echo_open.log");
  open_echo.pid = -1;

  // 3. The station identity may not publish cmd/manual: refused at start, naming its permissions.
  Proc refused{spawn({kPeral, "station", "--teleop", "--secure", ks_, "--identity", "station",
                      "--domain", domain_, "--port", "0", "--map-out", "", "--for", "60"},
                     dir_ / "refused.log")};
  EXPECT_EQ(wait_exit(refused.pid), 2) << slurp(dir_ / "refused.log");
  refused.pid = -1;
  EXPECT_NE(slurp(dir_ / "refused.log").find("identity 'station' may not publish 'cmd/manual'"),
            std::string::npos)
      << slurp(dir_ / "refused.log");
  EXPECT_NE(slurp(dir_ / "refused.log").find("identities/station/permissions.p7s"),
            std::string::npos);

  // 4. An open (unauthenticated) teleop publishes cmd/manual on the domain for a while: the
  // controller must not switch to manual.
  Proc open_teleop{spawn({kPeral, "station", "--teleop", "--domain", domain_, "--port", "0",
                          "--map-out", "", "--for", "120"},
                         dir_ / "open_teleop.log")};
  int port = 0;
  std::string token;
  ASSERT_TRUE(wait_for([&] { return station_link(dir_ / "open_teleop.log", port, token); }, 60))
      << slurp(dir_ / "open_teleop.log");
  EXPECT_EQ(token, "") << "no DDS Security: no page credential";
  int accepted = 0;
  for (int i = 0; i < 80; ++i) {  // 8 s of "holding the key"
    if (post_teleop(port, "").find("HTTP/1.1 204") != std::string::npos) ++accepted;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_GT(accepted, 60) << "the open station did publish cmd/manual";
  open_teleop.stop();
  EXPECT_EQ(slurp(dir_ / "robot.log").find("] manual"), std::string::npos)
      << slurp(dir_ / "robot.log");

  // 5. The teleop identity's commands do reach it (the control for 4); its page needs the token.
  Proc teleop{spawn({kPeral, "station", "--teleop", "--secure", ks_, "--domain", domain_, "--port",
                     "0", "--map-out", "", "--for", "150"},
                    dir_ / "teleop.log")};
  ASSERT_TRUE(wait_for([&] { return station_link(dir_ / "teleop.log", port, token); }, 60))
      << slurp(dir_ / "teleop.log");
  ASSERT_EQ(token.size(), 32u) << slurp(dir_ / "teleop.log");
  EXPECT_NE(post_teleop(port, "").find("HTTP/1.1 401"), std::string::npos);
  EXPECT_NE(http(port, "GET /api/state HTTP/1.1\r\nHost: s\r\nConnection: close\r\n\r\n")
                .find("HTTP/1.1 401"),
            std::string::npos);
  auto page =
      http(port, "GET /?token=" + token + " HTTP/1.1\r\nHost: s\r\nConnection: close\r\n\r\n");
  EXPECT_NE(page.find("HTTP/1.1 200"), std::string::npos);
  EXPECT_NE(page.find("Set-Cookie: peral_token=" + token), std::string::npos);
  EXPECT_NE(http(port, "GET /api/state HTTP/1.1\r\nHost: s\r\nCookie: peral_token=" + token +
                           "\r\nConnection: close\r\n\r\n")
                .find("HTTP/1.1 200"),
            std::string::npos);
  bool manual = wait_for(
      [&] {
        post_teleop(port, token);
        return slurp(dir_ / "robot.log").find("] manual") != std::string::npos;
      },
      120);
  EXPECT_TRUE(manual) << slurp(dir_ / "robot.log") << "\n--- teleop\n"
                      << slurp(dir_ / "teleop.log");
  teleop.stop();
  robot.stop();
}

TEST_F(SecureDds, TamperedPermissionsStopTheRobotAtStart) {
  const fs::path f = fs::path(ks_) / "identities/robot/permissions.p7s";
  std::string s = slurp(f);
  auto at = s.find("rt/goal");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 7, "rt/gaol");
  std::ofstream(f, std::ios::binary) << s;
  auto pid = spawn({kPeral, "run", (dir_ / "robot.yaml").string(), "--secure", ks_, "--for", "30"},
                   dir_ / "tampered.log");
  EXPECT_EQ(wait_exit(pid), 2) << slurp(dir_ / "tampered.log");
  auto log = slurp(dir_ / "tampered.log");
  EXPECT_NE(log.find(f.string() + ": signature does not verify"), std::string::npos) << log;
  // `host.security` in the config is the same switch: a keystore that is not there stops it too.
  std::ofstream(dir_ / "robot_missing.yaml")
      << "host: {name: robot, domain_id: " << domain_
      << ", clock: system, security: " << (dir_ / "nowhere").string()
      << "}\n"
         "components:\n"
         "  - {name: controller, type: controller}\n";
  pid = spawn({kPeral, "run", (dir_ / "robot_missing.yaml").string(), "--for", "30"},
              dir_ / "missing.log");
  EXPECT_EQ(wait_exit(pid), 2) << slurp(dir_ / "missing.log");
  EXPECT_NE(slurp(dir_ / "missing.log").find("nowhere/identities/robot: no identity 'robot'"),
            std::string::npos)
      << slurp(dir_ / "missing.log");
}
