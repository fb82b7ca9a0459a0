// Two real processes on loopback: the simulated robot stack (paced to real time, DDS on) and the
// ground station. The station must receive map stats and the latched map, and save a map that
// OctoMap reads back (checked with `peral map completeness`).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "process.hpp"

namespace fs = std::filesystem;

namespace {
const fs::path kDir = fs::temp_directory_path() / ("peral_station_" + std::to_string(::getpid()));

using peral::testing::slurp;
using peral::testing::spawn;
using peral::testing::wait_exit;
}  // namespace

TEST(Station, FollowsSimulatedRobotOverDds) {
  if (!fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_sim.so") ||
      !fs::exists(fs::path(PERAL_PLUGIN_DIR) / "libperal_component_mapping.so"))
    GTEST_SKIP() << "sim or mapping plugin not built";
  fs::create_directories(kDir);
  const int domain = 60 + ::getpid() % 150;
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  std::ofstream(kDir / "robot.yaml")
      << "host: {name: robot, domain_id: " << domain
      << ", clock: sim, pace: 1.0}\n"
         "components:\n"
         "  - {name: sim, type: sim, params: {world: lab, platform: sphere}}\n"
         "  - {name: ingest, type: lidar_ingest}\n"
         "  - {name: odometry, type: odometry}\n"
         "  - {name: mapping, type: mapping, params: {octomap_period: 1.0, stats_period: 0.5}}\n";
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
