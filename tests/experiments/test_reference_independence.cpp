// On-board-only adaptation: nothing the robot decides may depend on the reference survey. The
// same adaptive PERAL run in the lab with the mapping given the lab's reference, no reference,
// and the corridor's reference must produce bit-identical trajectories (the lockstep clock makes
// this exact); the reference only changes the completeness the mapping reports for metrics.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "peral/experiment/run_result.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using peral::testing::slurp;

namespace {

int sh(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

TEST(ReferenceIndependence, AdaptiveTrajectoryIsBitIdenticalWithAnyOrNoReference) {
  const std::string peral = std::string(PERAL_BIN_DIR) + "/peral";
  if (!fs::exists(peral)) GTEST_SKIP() << "peral executable not built";
  for (const char* t :
       {"sim", "lidar_ingest", "odometry", "mapping", "planner", "controller", "metrics"})
    if (!fs::exists(std::string(PERAL_PLUGIN_DIR) + "/libperal_component_" + t + ".so"))
      GTEST_SKIP() << "plugin " << t << " not built";
  const fs::path dir = fs::temp_directory_path() / ("peral_refindep_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string src = PERAL_SOURCE_DIR;
  // Coarse references (fast to build; their content is irrelevant to the robot by design).
  for (const char* w : {"lab", "corridor"})
    ASSERT_EQ(sh(peral + " world reference " + w +
                 " --resolution 0.2 --step 1.0 --world-stations-only --out " +
                 (dir / (std::string(w) + ".pcd")).string() + " > " + (dir / "ref.log").string() +
                 " 2>&1"),
              0)
        << slurp(dir / "ref.log");
  // Three "worlds": the lab each time, only the mapping's reference differs.
  std::ofstream(dir / "exp.yaml")
      << "experiment:\n  name: refindep\n  stack: " << src << "/config/experiments/stack.yaml\n"
      << "  duration_s: 12\n  seeds: [5]\n  reference: false\n  plots: []\n"
      << "worlds:\n"
      << "  - {name: own, file: " << src
      << "/config/worlds/lab.yaml, overrides: {mapping: {reference: " << (dir / "lab.pcd").string()
      << ", eval_resolution: 0.2}}}\n"
      << "  - {name: none, file: " << src
      << "/config/worlds/lab.yaml, overrides: {mapping: {reference: \"\"}}}\n"
      << "  - {name: other, file: " << src
      << "/config/worlds/lab.yaml, overrides: {mapping: {reference: "
      << (dir / "corridor.pcd").string() << ", eval_resolution: 0.2}}}\n"
      << "platforms:\n  - {name: peral, overrides: {sim: {platform: sphere}, controller: "
         "{excitation: adaptive}}}\n"
      << "trajectories: [figure8]\n";
  ASSERT_EQ(
      sh(peral + " experiment " + (dir / "exp.yaml").string() + " --out " + (dir / "out").string() +
         " --jobs 2 --plain > " + (dir / "exp.log").string() + " 2>&1"),
      0)
      << slurp(dir / "exp.log");
  const fs::path runs = dir / "out/runs";
  const auto truth = slurp(runs / "own/peral/figure8/s5/traj_truth.tum");
  const auto est = slurp(runs / "own/peral/figure8/s5/traj_estimate.tum");
  ASSERT_GT(truth.size(), 1000u);
  for (const char* w : {"none", "other"}) {
    EXPECT_TRUE(slurp(runs / w / "peral/figure8/s5/traj_truth.tum") == truth)
        << w << ": true trajectory differs";
    EXPECT_TRUE(slurp(runs / w / "peral/figure8/s5/traj_estimate.tum") == est)
        << w << ": odometry differs";
  }
  // The references were really loaded and scored differently (the test would be vacuous otherwise),
  // and the adaptive excitation was active.
  const auto own =
      peral::experiment::parse_csv(slurp(runs / "own/peral/figure8/s5/completeness.csv"));
  const auto other =
      peral::experiment::parse_csv(slurp(runs / "other/peral/figure8/s5/completeness.csv"));
  ASSERT_GE(own.size(), 5u);
  ASSERT_EQ(own.size(), other.size());
  EXPECT_GT(std::stod(own.back()[1]), 0.05);
  EXPECT_NE(own.back()[1], other.back()[1]);
  const auto ts = peral::experiment::parse_csv(slurp(runs / "own/peral/figure8/s5/timeseries.csv"));
  double max_amp = 0;
  for (std::size_t i = 1; i < ts.size(); ++i)
    if (!ts[i].back().empty()) max_amp = std::max(max_amp, std::stod(ts[i].back()));
  EXPECT_GT(max_amp, 0.01) << "adaptive excitation never switched on";
  if (!HasFailure()) fs::remove_all(dir);
}
