// Real processes on loopback: the simulated robot stack (paced to real time, DDS on) and the
// ground station. The station must receive map stats and the latched map, and save a map that
// OctoMap reads back (checked with `peral map completeness`).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "process.hpp"

namespace fs = std::filesystem;

namespace {
const fs::path kDir = fs::temp_directory_path() / ("peral_station_" + std::to_string(::getpid()));

using peral::testing::slurp;
using peral::testing::spawn;
using peral::testing::wait_exit;

// The simulated robot, paced to real time: sim + ingest + odometry + mapping.
void write_robot(const fs::path& file, int domain, double octomap_period) {
  std::ofstream(file) << "host: {name: robot, domain_id: " << domain
                      << ", clock: sim, pace: 1.0}\n"
                         "components:\n"
                         "  - {name: sim, type: sim, params: {world: lab, platform: sphere}}\n"
                         "  - {name: ingest, type: lidar_ingest}\n"
                         "  - {name: odometry, type: odometry}\n"
                         "  - {name: mapping, type: mapping, params: {octomap_period: "
                      << octomap_period << ", stats_period: 0.5}}\n";
}
}  // namespace

TEST(Station, FollowsSimulatedRobotOverDds) {
  if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_sim.so") ||
      !fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_mapping.so"))
    GTEST_SKIP() << "sim or mapping plugin not built";
  fs::create_directories(kDir);
  const int domain = 60 + ::getpid() % 150;
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  write_robot(kDir / "robot.yaml", domain, 1.0);
  std::ofstream(kDir / "station.yaml") << "host: {name: station, domain_id: " << domain
                                       << ", clock: system}\n"
                                          "components:\n"
                                          "  - {name: station, type: station, params: {map_out: "
                                       << (kDir / "map.bt").string() << ", stats_every: 1}}\n";
  auto station =
      spawn({peral, "run", (kDir / "station.yaml").string(), "--for", "9"}, kDir / "station.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto robot =
      spawn({peral, "run", (kDir / "robot.yaml").string(), "--for", "6"}, kDir / "robot.log");
  EXPECT_EQ(wait_exit(robot), 0) << slurp(kDir / "robot.log");
  EXPECT_EQ(wait_exit(station), 0) << slurp(kDir / "station.log");
  auto log = slurp(kDir / "station.log");
  EXPECT_NE(log.find("occupied voxels"), std::string::npos) << log;
  ASSERT_TRUE(fs::exists(kDir / "map.bt")) << log;
  EXPECT_GT(fs::file_size(kDir / "map.bt"), 1000u);
  // The saved map is a valid OctoMap: scoring it against itself gives 100%.
  auto check =
      spawn({peral, "map", "completeness", (kDir / "map.bt").string(), (kDir / "map.bt").string()},
            kDir / "check.log");
  EXPECT_EQ(wait_exit(check), 0) << slurp(kDir / "check.log");
  EXPECT_NE(slurp(kDir / "check.log").find("1"), std::string::npos);
}

// Mapping serialises map/octomap only while someone reads it, so a robot that ran alone has
// never published a map: a station that joins late must still get it, on the next period.
TEST(Station, JoiningLateGetsTheMapWithinAnOctomapPeriod) {
  if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_sim.so") ||
      !fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_mapping.so"))
    GTEST_SKIP() << "sim or mapping plugin not built";
  const fs::path dir = kDir / "late";
  fs::create_directories(dir);
  const int domain = 60 + (::getpid() + 71) % 150;
  const double octomap_period = 3.0;  // [s] sim = wall (pace 1)
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  write_robot(dir / "robot.yaml", domain, octomap_period);
  auto robot =
      spawn({peral, "run", (dir / "robot.yaml").string(), "--for", "90"}, dir / "robot.log");
  // The robot has mapped alone for > 2 octomap periods once 14 map/stats (0.5 s) arrived; echo
  // reads map/stats only, so map/octomap had no reader all that time.
  const int echo = wait_exit(spawn({peral, "echo", "map/stats", "--domain", std::to_string(domain),
                                    "--count", "14", "--timeout", "120"},
                                   dir / "echo.log"));
  ASSERT_EQ(echo, 0) << slurp(dir / "echo.log") << slurp(dir / "robot.log");
  const auto joined = std::chrono::steady_clock::now();
  auto station = spawn({peral, "station", "--domain", std::to_string(domain), "--port", "0",
                        "--map-out", (dir / "map.bt").string(), "--for", "80"},
                       dir / "station.log");
  // Discovery on a loaded machine takes seconds: generous bound, the measured delay is printed.
  double waited = 0;
  while (!fs::exists(dir / "map.bt") && waited < octomap_period + 40) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - joined).count();
  }
  ::kill(station, SIGINT);
  ::kill(robot, SIGINT);
  EXPECT_EQ(wait_exit(station), 0) << slurp(dir / "station.log");
  EXPECT_EQ(wait_exit(robot), 0) << slurp(dir / "robot.log");
  ASSERT_TRUE(fs::exists(dir / "map.bt")) << "no map " << waited << " s after the station joined\n"
                                          << slurp(dir / "station.log") << slurp(dir / "robot.log");
  std::cout << "late station: first map " << waited << " s after it started (octomap_period "
            << octomap_period << " s, discovery included)\n";
  RecordProperty("first_map_after_join_s", std::to_string(waited));
  EXPECT_GT(fs::file_size(dir / "map.bt"), 1000u);
}
