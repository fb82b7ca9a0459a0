// summary.md's ground-target section from run results (what runs.csv holds): found/misses,
// localisation error, time to detect and false alarms per world and platform, and the totals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "peral/experiment/summary.hpp"

using namespace peral::experiment;

namespace {

RunResult run(std::size_t world, std::size_t platform, int detected, double error, double t,
              int false_targets) {
  RunResult r;
  r.job.world = world;
  r.job.platform = platform;
  r.m.target_detected = detected;
  r.m.target_error_m = error;
  r.m.time_to_detect_s = t;
  r.m.false_targets = false_targets;
  return r;
}

ExperimentSpec spec() {
  ExperimentSpec s;
  s.name = "gt";
  s.reference.enabled = false;
  for (const char* w : {"hall", "lookalikes"}) {
    WorldSpec ws;
    ws.name = ws.label = w;
    s.worlds.push_back(ws);
  }
  for (const char* p : {"sphere", "wheeled"}) {
    Variant v;
    v.name = v.label = p;
    s.platforms.push_back(v);
  }
  return s;
}

}  // namespace

TEST(SummaryGroundTargets, PerWorldAndPlatformFoundMissesErrorTimeAndFalseAlarms) {
  const std::vector<RunResult> rs{
      run(0, 0, 1, 0.10, 3.0, 0),
      run(0, 0, 1, 0.20, 5.0, 1),
      run(0, 1, 0, -1, -1, 0),
      run(1, 0, 1, 0.05, 4.0, 2),
      run(1, 1, 1, 0.15, 9.0, 0),
      run(1, 1, -1, -1, -1, -1),  // no target and no targets message: not scored
  };
  const auto md = summary_markdown(spec(), rs, rs.size(), {}, false);
  ASSERT_NE(md.find("## Ground targets"), std::string::npos) << md;
  EXPECT_NE(md.find("| hall | sphere | 2/2 | 0 | 0.150 ± 0.071 | 4.0 ± 1.4 (3.0–5.0) | 1 | 1/2 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| hall | wheeled | 0/1 | 1 | – | – | 0 | 0/1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| lookalikes | sphere | 1/1 | 0 | 0.050 ± 0.000 | 4.0 ± 0.0 (4.0–4.0) | 2 | "
                    "1/1 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("target confirmed in 4 of 5 runs with a target (80 %); localisation error "
                    "median 0.125 m (max 0.200 m); time to detect median 4.5 s; 3 false alarms in "
                    "2 of 5 runs."),
            std::string::npos)
      << md;
}

TEST(SummaryGroundTargets, NoSectionWithoutTargets) {
  const std::vector<RunResult> rs{run(0, 0, -1, -1, -1, -1)};
  EXPECT_EQ(summary_markdown(spec(), rs, 1, {}, false).find("## Ground targets"),
            std::string::npos);
}

// The "CPU per component" table: medians per world of the profile.csv figures.
TEST(SummaryCpu, ComponentTableFromTheRunsProfiles) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("peral_summary_cpu_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = (dir / "profile.csv").string();
  {
    std::ofstream o(file);
    o << "kind,component,name,calls,cpu_s,wall_s\n"
         "process,,,,8.5,20\n"
         "component,mapping,mapping,10,5.0,\n"  // instance name, type
         "component,odometry,odometry,10,2.0,\n"
         "component,ingest,lidar_ingest,10,0.5,\n"
         "component,odom_b,odometry,10,bad,\n"  // unparsable: skipped
         "callback,mapping,sub cloud,10,4.0,\n";
  }
  const auto cpu = read_profile_cpu(file);
  ASSERT_EQ(cpu.size(), 3u);
  EXPECT_DOUBLE_EQ(cpu.at("mapping"), 5.0);
  EXPECT_DOUBLE_EQ(cpu.at("odometry"), 2.0);
  EXPECT_DOUBLE_EQ(cpu.at("ingest"), 0.5);  // by instance name, not type
  EXPECT_TRUE(read_profile_cpu((dir / "missing.csv").string()).empty());
  std::filesystem::remove_all(dir);

  std::vector<RunResult> rs;
  for (double m : {4.0, 5.0, 9.0}) {  // world 0: medians mapping 5, odometry 2, process 8
    RunResult r = run(0, 0, -1, -1, -1, -1);
    r.m.duration_s = 60;
    r.cpu_s = m + 3.0;
    r.component_cpu_s = {{"mapping", m}, {"odometry", 2.0}};
    rs.push_back(r);
  }
  const auto md = summary_markdown(spec(), rs, rs.size(), {}, false);
  ASSERT_NE(md.find("## CPU per component"), std::string::npos) << md;
  EXPECT_NE(
      md.find("| world | runs | sim s per CPU s | process CPU s | mapping | odometry | rest |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| hall | 3 | 7.50 | 8.00 | 5.00 | 2.00 | 1.00 |"), std::string::npos) << md;
  // No profiles: no section.
  EXPECT_EQ(summary_markdown(spec(), {run(0, 0, -1, -1, -1, -1)}, 1, {}, false)
                .find("## CPU per component"),
            std::string::npos);
}
