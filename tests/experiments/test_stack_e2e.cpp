// The shipped stack template end to end: a few simulated seconds per platform through the
// real components (sim, ingest, odometry, mapping, planner, controller) and the metrics
// recorder; same seeds give the same rows with --jobs 1 and --jobs 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "peral/experiment/run_result.hpp"
#include "process.hpp"

namespace fs = std::filesystem;

namespace {

using peral::testing::slurp;

class StackE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    peral_ = std::string(PERAL_BIN_DIR) + "/peral";
    if (!fs::exists(peral_)) GTEST_SKIP() << "peral executable not built";
    for (const char* t :
         {"sim", "lidar_ingest", "odometry", "mapping", "planner", "controller", "metrics"})
      if (!fs::exists(std::string(PERAL_PLUGIN_DIR) + "/libperal_component_" + t + ".so"))
        GTEST_SKIP() << "plugin " << t << " not built";
    dir_ = fs::temp_directory_path() / ("peral_stack_e2e_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string src = PERAL_SOURCE_DIR;
    std::ofstream(dir_ / "exp.yaml")
        << "experiment:\n  name: stack_e2e\n  stack: " << src << "/config/experiments/stack.yaml\n"
        << "  duration_s: 4\n  seeds: [3]\n  reference: false\n  plots: [trajectory, pitch]\n"
        << "worlds:\n  - {name: lab, file: " << src << "/config/worlds/lab.yaml}\n"
        << "platforms:\n"
        << "  - {name: fixed, overrides: {sim: {platform: wheeled}, controller: {excitation: "
           "\"off\"}}}\n"
        << "  - {name: peral, overrides: {sim: {platform: sphere}, controller: {excitation: "
           "adaptive}}}\n"
        << "trajectories: [circle]\n";
  }
  void TearDown() override {
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
  }
  int run(const std::string& out, int jobs) {
    const std::string cmd = peral_ + " experiment " + (dir_ / "exp.yaml").string() + " --out " +
                            (dir_ / out).string() + " --jobs " + std::to_string(jobs) +
                            " --plain > " + (dir_ / (out + ".log")).string() + " 2>&1";
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  std::string peral_;
  fs::path dir_;
};

}  // namespace

TEST_F(StackE2E, TwoPlatformsDeterministicAcrossJobs) {
  ASSERT_EQ(run("a", 2), 0) << slurp(dir_ / "a.log");
  ASSERT_EQ(run("b", 1), 0) << slurp(dir_ / "b.log");
  const auto a = peral::experiment::parse_csv(slurp(dir_ / "a/runs.csv"));
  const auto b = peral::experiment::parse_csv(slurp(dir_ / "b/runs.csv"));
  const auto& cols = peral::experiment::runs_csv_columns();
  ASSERT_EQ(a.size(), 3u) << slurp(dir_ / "a.log");
  ASSERT_EQ(b.size(), 3u);
  auto col = [&](const char* name) {
    return std::find(cols.begin(), cols.end(), name) - cols.begin();
  };
  for (std::size_t i = 1; i < a.size(); ++i) {
    EXPECT_EQ(a[i][col("status")], "ok") << a[i][col("reason")] << "\n"
                                         << slurp(dir_ / "a" / a[i][col("run_dir")] / "log.txt");
    EXPECT_FALSE(a[i][col("tracking_error_mean_m")].empty());
    EXPECT_FALSE(a[i][col("energy_j")].empty());
    EXPECT_LT(std::stod(a[i][col("tracking_error_max_m")]), 1.0);
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (cols[c] == "realtime_factor" || cols[c] == "wall_s" || cols[c].rfind("cpu", 0) == 0)
        continue;
      EXPECT_EQ(a[i][c], b[i][c]) << "row " << i << " column " << cols[c];
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "a/plots/trajectory_lab_circle.png"));
  EXPECT_TRUE(fs::exists(dir_ / "a/runs/lab/peral/circle/s3/traj_estimate.tum"));
  EXPECT_TRUE(fs::exists(dir_ / "a/runs/lab/peral/circle/s3/map.bt"));
}
