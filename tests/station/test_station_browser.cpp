// The operator's view, for real: a simulated robot (tactical hall, circling the lying dummy, paced
// to real time) and `peral station` run as separate processes on loopback DDS; headless Chromium
// loads the page; two screenshots seconds apart (kept in the build's test-artifacts/station/),
// and the page's own state must show that the robot moved and a ground target appeared.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "cdp_pipe.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using peral::testing::Chromium;
using peral::testing::slurp;
using peral::testing::spawn;
using peral::testing::wait_exit;

namespace {

const fs::path kDir =
    fs::temp_directory_path() / ("peral_station_browser_" + std::to_string(::getpid()));

// Poll `fn` until it returns true or `seconds` pass.
template <class F>
bool wait_for(double seconds, F fn) {
  auto end = std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                 std::chrono::duration<double>(seconds));
  while (std::chrono::steady_clock::now() < end) {
    if (fn()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  return false;
}

int station_port(const fs::path& log) {
  std::smatch m;
  std::string s = slurp(log);
  static const std::regex re("station view on http://127\\.0\\.0\\.1:([0-9]+)/");
  return std::regex_search(s, m, re) ? std::stoi(m[1]) : 0;
}

void stop(pid_t pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGINT);
  wait_exit(pid);
}

}  // namespace

std::string robot_config(int domain, double seconds_of_real_time) {
  (void)seconds_of_real_time;
  return "host: {name: robot, domain_id: " + std::to_string(domain) +
         ", clock: sim, pace: 1.0}\n"
         "components:\n"
         "  - {name: sim, type: sim, params: {world: tactical, platform: sphere, start: [3.0, 1.7, "
         "0]}}\n"
         "  - {name: ingest, type: lidar_ingest}\n"
         "  - {name: odometry, type: odometry, params: {initial_pose: [3.0, 1.7, 0.3, 0, 0, 0]}}\n"
         "  - {name: mapping, type: mapping, params: {octomap_period: 1.0, stats_period: 0.5}}\n"
         "  - {name: planner, type: planner, params: {mode: trajectory, shape: circle, "
         "circle_radius: 1.3, speed: 0.4,"
         " laps: 3, origin_x: 3.0, origin_y: 1.7, heading: 0.0, start_delay: 1.0}}\n"
         "  - {name: controller, type: controller, params: {mode: trajectory, excitation: "
         "adaptive}}\n";
}

TEST(StationBrowser, PageShowsTheRobotMovingAndATargetAppearing) {
  auto chromium = peral::testing::find_chromium();
  if (chromium.empty())
    GTEST_SKIP() << "chromium not installed (Debian package chromium; ./dev deps installs it)";
  for (auto* p : {"sim", "mapping", "planner", "controller", "station"})
    if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / (std::string("libperal_component_") + p + ".so")))
      GTEST_SKIP() << p << " plugin not built";
  ::setenv("PERAL_LOCALHOST_ONLY", "1", 1);  // every process of this test keeps DDS on loopback
  fs::create_directories(kDir);
  const fs::path artifacts = fs::path(PERAL_ARTIFACT_DIR) / "station";
  fs::create_directories(artifacts);
  const int domain = 60 + ::getpid() % 150;
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  std::ofstream(kDir / "robot.yaml") << robot_config(domain, 60);

  // The station first (it must cope with the robot joining later), on any free port.
  pid_t station = spawn({peral, "station", "--domain", std::to_string(domain), "--port", "0",
                         "--map-out", (kDir / "map.bt").string(), "--for", "150"},
                        kDir / "station.log");
  int port = 0;
  ASSERT_TRUE(wait_for(30, [&] { return (port = station_port(kDir / "station.log")) > 0; }))
      << slurp(kDir / "station.log");
  pid_t robot =
      spawn({peral, "run", (kDir / "robot.yaml").string(), "--for", "120"}, kDir / "robot.log");

  {
    Chromium browser(chromium, kDir / "profile", kDir / "chromium.log");
    ASSERT_TRUE(browser.ok());
    ASSERT_TRUE(browser.open("http://127.0.0.1:" + std::to_string(port) + "/"))
        << slurp(kDir / "chromium.log");
    const std::string probe =
        "JSON.stringify(window.peral ? {connected: peral.connected, updates: peral.updates, maps: "
        "peral.mapUpdates,"
        " drawn: peral.drawn, pose: peral.state && peral.state.pose, targets: peral.state ? "
        "peral.state.targets : [],"
        " topics: peral.state ? peral.state.topics.length : 0} : null)";
    nlohmann::json first, second;
    auto read = [&] {
      auto v = browser.eval(probe);
      return v.is_string() ? nlohmann::json::parse(v.get<std::string>(), nullptr, false)
                           : nlohmann::json();
    };
    ASSERT_TRUE(wait_for(90,
                         [&] {
                           first = read();
                           return first.is_object() && first["connected"] == true &&
                                  first["pose"].is_object() && first["maps"].get<int>() > 0;
                         }))
        << "page never showed a pose and a map: " << first.dump() << "\n"
        << slurp(kDir / "station.log");
    EXPECT_TRUE(browser.screenshot(artifacts / "station_1.png"));
    const double x0 = first["pose"]["x"], y0 = first["pose"]["y"];

    bool moved_and_found = wait_for(120, [&] {
      second = read();
      if (!second.is_object() || !second["pose"].is_object()) return false;
      double d = std::hypot(second["pose"]["x"].get<double>() - x0,
                            second["pose"]["y"].get<double>() - y0);
      return d > 0.5 && !second["targets"].empty();
    });
    EXPECT_TRUE(browser.screenshot(artifacts / "station_2.png"));
    ASSERT_TRUE(moved_and_found) << "first: " << first.dump() << "\nlast: " << second.dump() << "\n"
                                 << slurp(kDir / "robot.log");
    EXPECT_GT(second["updates"].get<int>(), first["updates"].get<int>()) << "live updates";
    EXPECT_GT(second["drawn"].get<int>(), 1);
    EXPECT_GE(second["topics"].get<int>(), 5) << "topic rates listed";
    auto& t = second["targets"][0];
    EXPECT_NEAR(t["x"].get<double>(), 3.2, 1.0) << "the dummy lies at (3.2, 2.8)";
    EXPECT_NEAR(t["y"].get<double>(), 2.8, 1.0);
    EXPECT_GT(t["confidence"].get<double>(), 0.0);
    std::ofstream(artifacts / "page_state.json") << second.dump(2);
  }
  stop(robot);
  stop(station);
  EXPECT_TRUE(fs::exists(artifacts / "station_1.png"));
  EXPECT_GT(fs::file_size(artifacts / "station_2.png"), 10000u);
  fs::remove_all(kDir);
}
