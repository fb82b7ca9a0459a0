// `peral experiment` end to end with a stand-in robot plugin (no real stack needed): CSV
// schema, one row per run, failures recorded with reasons, plots and summary written,
// determinism across --jobs, interrupt keeps finished runs.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "peral/experiment/run_result.hpp"
#include "process.hpp"

namespace fs = std::filesystem;
using peral::experiment::parse_csv;

namespace {

using peral::testing::slurp;

class ExperimentE2E : public ::testing::Test {
 protected:
  void SetUp() override {
    peral_ = std::string(PERAL_BIN_DIR) + "/peral";
    if (!fs::exists(peral_)) GTEST_SKIP() << "peral executable not built: " << peral_;
    dir_ = fs::temp_directory_path() /
           ("peral_e2e_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "world.yaml") << "floor: true\n";
    std::ofstream(dir_ / "stack.yaml")
        << "host:\n  name: fake\n  plugin_path: ['" << PERAL_PLUGIN_DIR << "', '"
        << EXP_TEST_PLUGIN_DIR << "']\n"
        << "components:\n  - {name: robot, type: exp_fake_robot, params: {noise: 0.01}}\n";
  }
  void TearDown() override {
    if (!dir_.empty() && !HasFailure()) fs::remove_all(dir_);
  }
  void write_experiment(const std::string& platforms, double duration,
                        const std::string& seeds = "[1, 2]") {
    std::ofstream(dir_ / "exp.yaml")
        << "experiment:\n  name: tiny\n  stack: stack.yaml\n  duration_s: " << duration
        << "\n  seeds: " << seeds << "\n  reference: false\n"
        << "worlds:\n  - {name: lab, file: world.yaml, target: [2, 0, 0.1]}\n"
        << "platforms:\n"
        << platforms << "trajectories:\n  - {name: circle}\n";
  }
  int run(const std::string& out, int jobs) {
    const std::string cmd = peral_ + " experiment " + (dir_ / "exp.yaml").string() + " --out " +
                            (dir_ / out).string() + " --jobs " + std::to_string(jobs) +
                            " --plain > " + (dir_ / (out + ".log")).string() + " 2>&1";
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  std::vector<std::vector<std::string>> csv(const std::string& out) {
    return parse_csv(slurp(dir_ / out / "runs.csv"));
  }

  std::string peral_;
  fs::path dir_;
};

const char* kPlatforms =
    "  - {name: good, label: Good robot, overrides: {robot: {lag: 0.1, odom_offset: 0.05}}}\n"
    "  - {name: lazy, label: Lazy robot, overrides: {robot: {lag: 0.4, completeness_rate: 0.05}}}\n"
    "  - {name: broken, overrides: {robot: {fail_at: 1.0}}}\n"
    "  - {name: crashing, overrides: {robot: {abort_at: 1.0}}}\n";

}  // namespace

TEST_F(ExperimentE2E, TinyMatrixWritesCsvSummaryAndPlots) {
  write_experiment(kPlatforms, 3.0);
  EXPECT_EQ(run("out", 2), 0) << slurp(dir_ / "out.log");
  const auto rows = csv("out");
  ASSERT_EQ(rows.size(), 1u + 4 * 2) << slurp(dir_ / "out.log");
  const auto& cols = peral::experiment::runs_csv_columns();
  ASSERT_EQ(rows[0], cols);
  auto col = [&](const char* name) {
    return std::find(cols.begin(), cols.end(), name) - cols.begin();
  };
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_EQ(r.size(), cols.size());
    const std::string platform = r[col("platform")];
    if (platform == "good" || platform == "lazy") {
      EXPECT_EQ(r[col("status")], "ok") << r[col("reason")];
      EXPECT_NEAR(std::stod(r[col("duration_s")]), 3.0, 0.05);
      // Lag of a on the unit circle: chord 2 sin(a/2), plus a little noise.
      const double lag = platform == "good" ? 0.1 : 0.4;
      EXPECT_NEAR(std::stod(r[col("tracking_error_mean_m")]), 2 * std::sin(lag / 2), 0.02);
      EXPECT_NEAR(std::stod(r[col("energy_j")]), 5.0 * 3.0, 0.2);
      EXPECT_EQ(r[col("target_detected")], "1");
      EXPECT_NEAR(std::stod(r[col("time_to_detect_s")]), 2.0, 0.05);
      EXPECT_NEAR(std::stod(r[col("target_error_m")]), 0.1, 1e-3);
      EXPECT_GT(std::stod(r[col("realtime_factor")]), 0.0);
      if (platform == "good") {
        EXPECT_NEAR(std::stod(r[col("ate_rmse_m")]), 0.05, 1e-3);
      }
      if (platform == "lazy") {
        EXPECT_NEAR(std::stod(r[col("completeness")]), 0.15, 0.01);
      }
    } else {
      EXPECT_EQ(r[col("status")], "failed");
      EXPECT_FALSE(r[col("reason")].empty());
    }
    if (platform == "broken") {
      EXPECT_NE(r[col("reason")].find("fake failure on purpose"), std::string::npos)
          << r[col("reason")];
    }
    if (platform == "crashing") {
      EXPECT_NE(r[col("reason")].find("signal"), std::string::npos) << r[col("reason")];
    }
  }
  // Per-run files.
  const fs::path run = dir_ / "out/runs/lab/good/circle/s1";
  for (const char* f : {"host.yaml", "metrics.yaml", "traj_estimate.tum", "traj_truth.tum",
                        "timeseries.csv", "log.txt", "profile.csv"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  // Plots are PNGs.
  for (const char* p : {"trajectory_lab_circle.png", "tracking_error_lab_circle.png",
                        "completeness_lab.png", "pitch_lab.png"}) {
    const auto bytes = slurp(dir_ / "out/plots" / p);
    ASSERT_GT(bytes.size(), 8u) << p;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << p;
  }
  // Summary: one table row per platform, failures counted.
  const auto md = slurp(dir_ / "out/summary.md");
  EXPECT_NE(md.find("| Good robot | 2/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| broken | 0/2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("4 failed"), std::string::npos) << md;
  EXPECT_NE(md.find("## Failed runs"), std::string::npos);
  EXPECT_NE(md.find("## CPU per component"), std::string::npos) << md;
  EXPECT_NE(slurp(dir_ / "out.log").find("Good robot"), std::string::npos);  // the table on stdout
}

TEST_F(ExperimentE2E, SameSeedSameRowsRegardlessOfJobs) {
  write_experiment(
      "  - {name: good, overrides: {robot: {lag: 0.1, noise: 0.05}}}\n"
      "  - {name: other, overrides: {robot: {lag: 0.2, noise: 0.05}}}\n",
      2.0, "[7, 8]");
  ASSERT_EQ(run("j1", 1), 0) << slurp(dir_ / "j1.log");
  ASSERT_EQ(run("j2", 2), 0) << slurp(dir_ / "j2.log");
  const auto a = csv("j1"), b = csv("j2");
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(a.size(), b.size());
  const auto& cols = peral::experiment::runs_csv_columns();
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (cols[c] == "realtime_factor" || cols[c] == "wall_s" || cols[c].rfind("cpu", 0) == 0)
        continue;  // timing
      EXPECT_EQ(a[i][c], b[i][c]) << "row " << i << " column " << cols[c];
    }
  // Different seeds really differ (noise is seeded per run).
  EXPECT_NE(a[1][7], a[2][7]);
}

TEST_F(ExperimentE2E, InterruptKeepsFinishedRuns) {
  // Three runs, one at a time; the later ones are slow. Interrupt once the first is recorded.
  write_experiment(
      "  - {name: fast}\n  - {name: slow1, overrides: {robot: {slow: 3000}}}\n"
      "  - {name: slow2, overrides: {robot: {slow: 3000}}}\n",
      30.0, "[1]");
  const std::string out = (dir_ / "out").string();
  const pid_t pid = peral::testing::spawn(
      {peral_, "experiment", (dir_ / "exp.yaml").string(), "--out", out, "--jobs", "1", "--plain"},
      dir_ / "int.log");
  // Wait (bounded) for the first finished row, then interrupt like Ctrl-C would.
  bool seen = false;
  for (int i = 0; i < 1200 && !seen; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    seen = csv("out").size() >= 2;
  }
  ::kill(pid, SIGINT);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(seen) << slurp(dir_ / "int.log");
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 130) << slurp(dir_ / "int.log");
  const auto rows = csv("out");
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[1][1], "fast");
  EXPECT_EQ(rows[1][15], "ok");
  EXPECT_EQ(rows.back()[15], "interrupted");
  EXPECT_NE(slurp(dir_ / "out/summary.md").find("INTERRUPTED"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "out/runs/lab/fast/circle/s1/metrics.yaml"));
}

// The column order itself is RunsCsv.SchemaStartsWithTheRequiredColumns (experiment_config_test).
TEST_F(ExperimentE2E, CsvRowsCarryTheNewColumns) {
  const auto& cols = peral::experiment::runs_csv_columns();
  // The fake robot's LiDAR rides at 0.125 m; a retracted false alarm still counts.
  write_experiment(
      "  - {name: good, overrides: {robot: {lag: 0.1}}}\n"
      "  - {name: alarmed, overrides: {robot: {lag: 0.1, false_alarm: true}}}\n",
      2.0, "[1]");
  ASSERT_EQ(run("out", 1), 0) << slurp(dir_ / "out.log");
  const auto rows = csv("out");
  ASSERT_EQ(rows.size(), 3u);
  auto at = [&](std::size_t row, const char* name) {
    return rows[row][std::find(cols.begin(), cols.end(), name) - cols.begin()];
  };
  EXPECT_NEAR(std::stod(at(1, "lidar_height_m")), 0.125, 1e-6);
  EXPECT_EQ(at(1, "false_targets"), "0");
  EXPECT_EQ(at(2, "false_targets"), "1");
  EXPECT_EQ(at(2, "target_detected"), "1");
}

TEST_F(ExperimentE2E, FourShardsMergedEqualTheUnshardedRun) {
  write_experiment(
      "  - {name: good, overrides: {robot: {lag: 0.1, noise: 0.05}}}\n"
      "  - {name: other, overrides: {robot: {lag: 0.2, noise: 0.05}}}\n"
      "  - {name: third, overrides: {robot: {lag: 0.3, noise: 0.02}}}\n",
      2.0, "[1, 2]");
  ASSERT_EQ(run("whole", 2), 0) << slurp(dir_ / "whole.log");
  std::string dirs;
  for (int k = 0; k < 4; ++k) {
    const std::string out = "shard" + std::to_string(k);
    const std::string cmd = peral_ + " experiment " + (dir_ / "exp.yaml").string() + " --shard " +
                            std::to_string(k) + "/4 --out " + (dir_ / out).string() +
                            " --jobs 1 --plain > " + (dir_ / (out + ".log")).string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir_ / (out + ".log"));
    EXPECT_LT(csv(out).size(), 1u + 6) << "a shard runs a slice, not everything";
    dirs.append(" ").append((dir_ / out).string());
  }
  const std::string merge = peral_ + " experiment merge " + (dir_ / "merged").string() + dirs +
                            " > " + (dir_ / "merge.log").string() + " 2>&1";
  ASSERT_EQ(std::system(merge.c_str()), 0) << slurp(dir_ / "merge.log");
  const auto a = csv("whole"), b = csv("merged");
  ASSERT_EQ(a.size(), 1u + 6);
  ASSERT_EQ(a.size(), b.size());
  const auto& timing = peral::experiment::timing_columns();
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t c = 0; c < a[0].size(); ++c) {
      if (std::find(timing.begin(), timing.end(), a[0][c]) != timing.end()) continue;
      EXPECT_EQ(a[i][c], b[i][c]) << "row " << i << " column " << a[0][c];
    }
  EXPECT_TRUE(fs::exists(dir_ / "merged/summary.md"));
  EXPECT_TRUE(fs::exists(dir_ / "merged/runs/lab/third/circle/s2/metrics.yaml"));
  // A shard given twice is refused, naming the run.
  const std::string twice = peral_ + " experiment merge " + (dir_ / "m2").string() + " " +
                            (dir_ / "shard0").string() + " " + (dir_ / "shard0").string() + " > " +
                            (dir_ / "m2.log").string() + " 2>&1";
  const int st = std::system(twice.c_str());
  EXPECT_EQ(WIFEXITED(st) ? WEXITSTATUS(st) : -1, 2);
  EXPECT_NE(slurp(dir_ / "m2.log").find("is in both"), std::string::npos) << slurp(dir_ / "m2.log");
  // Bad shard syntax is a clear error.
  const std::string bad = peral_ + " experiment " + (dir_ / "exp.yaml").string() +
                          " --shard 4/4 --out " + (dir_ / "bad").string() + " > " +
                          (dir_ / "bad.log").string() + " 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_NE(slurp(dir_ / "bad.log").find("0 <= K < N"), std::string::npos)
      << slurp(dir_ / "bad.log");
}
