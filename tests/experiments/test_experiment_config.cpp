// Experiment YAML parsing (errors with file:line), job expansion, host config generation,
// runs.csv schema.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <iterator>
#include <unistd.h>

#include "peral/experiment/experiment_spec.hpp"
#include "peral/experiment/job.hpp"
#include "peral/experiment/run_result.hpp"

namespace fs = std::filesystem;
using namespace peral::experiment;

namespace {

class ExperimentConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("peral_expcfg_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    write(
        "stack.yaml",
        "host: {name: t, clock: sim}\n"
        "components:\n"
        "  - {name: sim, type: sim, params: {world: '${world_file}', platform: sphere, start: "
        "['${start_x}', '${start_y}', '${start_yaw_deg}']}}\n"
        "  - {name: planner, type: planner, params: {shape: circle, heading: '${start_yaw_rad}'}}\n"
        "  - {name: controller, type: controller, params: {excitation: 'off'}}\n"
        "  - {name: mapping, type: mapping, params: {reference: '${reference}', output: "
        "'${run_dir}/map.bt'}}\n");
    write("lab.yaml", "floor: true\nstart: [1.5, -2, 90]\n");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  // Parse `text` and return the error message ("" when it parses).
  std::string error_of(const std::string& text) {
    const auto file = write("exp.yaml", text);
    try {
      parse_experiment(text, file);
    } catch (const ExperimentError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

const char* kGood =
    "experiment:\n"
    "  name: t\n"
    "  stack: stack.yaml\n"
    "  duration_s: 5\n"
    "  seeds: [1, 2]\n"
    "worlds:\n"
    "  - {name: lab, file: lab.yaml, target: [1, 2, 0.1]}\n"
    "platforms:\n"
    "  - name: fixed\n"
    "    label: Wheeled + fixed LiDAR\n"
    "    overrides: {sim: {platform: wheeled, tag: 'seed${seed}'}}\n"
    "  - name: peral\n"
    "    overrides: {controller: {excitation: adaptive}}\n"
    "trajectories: [figure8, circle]\n";

}  // namespace

TEST_F(ExperimentConfig, ParsesAndExpandsTheMatrix) {
  const auto spec = parse_experiment(kGood, write("exp.yaml", kGood));
  EXPECT_EQ(spec.name, "t");
  ASSERT_EQ(spec.platforms.size(), 2u);
  EXPECT_EQ(spec.platforms[0].label, "Wheeled + fixed LiDAR");
  EXPECT_EQ(spec.platforms[1].label, "peral");
  const auto jobs = expand_jobs(spec);
  ASSERT_EQ(jobs.size(), 1u * 2 * 2 * 2);
  EXPECT_EQ(jobs[0].id, "lab/fixed/figure8/s1");
  EXPECT_EQ(jobs[1].id, "lab/fixed/figure8/s2");
  EXPECT_EQ(jobs[2].id, "lab/peral/figure8/s1");
  EXPECT_EQ(filter_jobs(jobs, "peral,circle").size(), 2u);
  EXPECT_EQ(filter_jobs(jobs, "").size(), jobs.size());
}

TEST_F(ExperimentConfig, HostConfigHasOverridesPlaceholdersAndMetrics) {
  const auto spec = parse_experiment(kGood, write("exp.yaml", kGood));
  const auto jobs = expand_jobs(spec);
  const auto& j = jobs[2];  // lab / peral / figure8 / s1
  const YAML::Node cfg = make_host_config(spec, j, "/out/run", "/out/ref.pcd");
  EXPECT_EQ(cfg["host"]["clock"].as<std::string>(), "sim");
  EXPECT_FALSE(cfg["host"]["dds"].as<bool>());
  EXPECT_EQ(cfg["host"]["seed"].as<int>(), 1);
  EXPECT_EQ(cfg["host"]["profile"].as<std::string>(), "/out/run/profile.csv");
  const auto comps = cfg["components"];
  ASSERT_EQ(comps.size(), 5u);
  EXPECT_EQ(comps[0]["params"]["world"].as<std::string>(),
            (dir_ / "lab.yaml").lexically_normal().string());
  EXPECT_EQ(comps[0]["params"]["platform"].as<std::string>(),
            "sphere");  // peral keeps the template's
  EXPECT_EQ(comps[1]["params"]["shape"].as<std::string>(), "figure8");
  // Start pose from the world file, into every place the template asks for it.
  EXPECT_EQ(comps[0]["params"]["start"].as<std::vector<double>>(),
            (std::vector<double>{1.5, -2, 90}));
  EXPECT_NEAR(comps[1]["params"]["heading"].as<double>(), M_PI / 2, 1e-9);
  EXPECT_EQ(comps[2]["params"]["excitation"].as<std::string>(), "adaptive");
  EXPECT_EQ(comps[3]["params"]["reference"].as<std::string>(), "/out/ref.pcd");
  EXPECT_EQ(comps[3]["params"]["output"].as<std::string>(), "/out/run/map.bt");
  EXPECT_EQ(comps[4]["type"].as<std::string>(), "metrics");
  EXPECT_EQ(comps[4]["params"]["out_dir"].as<std::string>(), "/out/run");
  EXPECT_EQ(comps[4]["params"]["target"].size(), 3u);
  // Platform 0 overrides the sim platform.
  EXPECT_EQ(make_host_config(spec, jobs[0], "/o", "")["components"][0]["params"]["platform"]
                .as<std::string>(),
            "wheeled");
  // Placeholders are filled in override values too.
  EXPECT_EQ(
      make_host_config(spec, jobs[1], "/o", "")["components"][0]["params"]["tag"].as<std::string>(),
      "seed2");
  // A per-trajectory start replaces the world's start for that trajectory only.
  auto spec2 = spec;
  spec2.worlds[0].starts["circle"] = {5, 6, 0};
  const auto jc = filter_jobs(expand_jobs(spec2), "fixed/circle/s1").at(0);
  EXPECT_EQ(make_host_config(spec2, jc, "/o", "")["components"][0]["params"]["start"]
                .as<std::vector<double>>(),
            (std::vector<double>{5, 6, 0}));
  // Distinct jobs get distinct domain ids (in case DDS is switched on).
  EXPECT_NE(make_host_config(spec, jobs[0], "/o", "")["host"]["domain_id"].as<int>(),
            make_host_config(spec, jobs[1], "/o", "")["host"]["domain_id"].as<int>());
}

// ${reference_bt}: the survey's .bt beside the PCD when it exists or is still to be built (the
// runner builds both together), the PCD itself when only the PCD exists (an older cache).
TEST_F(ExperimentConfig, ReferenceBtIsTheOctreeBesideThePcd) {
  std::ifstream in(dir_ / "stack.yaml");
  std::string stack((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  stack.replace(stack.find("${reference}"), 12, "${reference_bt}");
  write("stack.yaml", stack);
  const auto spec = parse_experiment(kGood, write("exp.yaml", kGood));
  const auto job = expand_jobs(spec).at(0);
  auto ref_of = [&](const std::string& pcd) {
    return make_host_config(spec, job, "/o", pcd)["components"][3]["params"]["reference"]
        .as<std::string>();
  };
  const std::string pcd = (dir_ / "lab_0.1.pcd").string(), bt = (dir_ / "lab_0.1.bt").string();
  EXPECT_EQ(ref_of(pcd), bt);  // neither exists yet
  write("lab_0.1.pcd", "x");
  EXPECT_EQ(ref_of(pcd), pcd);  // a PCD without its .bt
  write("lab_0.1.bt", "x");
  EXPECT_EQ(ref_of(pcd), bt);
  EXPECT_EQ(ref_of(""), "");  // no reference
}

TEST_F(ExperimentConfig, UnknownKeyNamesFileLineAndValidKeys) {
  std::string text = kGood;
  text.replace(text.find("  duration_s: 5"), 15, "  durration_s: 5");
  const auto err = error_of(text);
  EXPECT_NE(err.find("exp.yaml:4:"), std::string::npos) << err;
  EXPECT_NE(err.find("durration_s"), std::string::npos) << err;
  EXPECT_NE(err.find("duration_s"), std::string::npos) << err;  // listed as valid
}

TEST_F(ExperimentConfig, OverrideOfUnknownComponentIsAnError) {
  std::string text = kGood;
  text.replace(text.find("{controller: {excitation"), 12, "{controler:");
  const auto err = error_of(text);
  EXPECT_NE(err.find("exp.yaml:13:"), std::string::npos) << err;
  EXPECT_NE(err.find("controler"), std::string::npos) << err;
}

TEST_F(ExperimentConfig, BadValuesAndMissingPieces) {
  std::string bad_num = kGood;
  bad_num.replace(bad_num.find("duration_s: 5"), 13, "duration_s: soon");
  EXPECT_NE(error_of(bad_num).find("exp.yaml:4:"), std::string::npos) << error_of(bad_num);

  std::string missing_world = kGood;
  missing_world.replace(missing_world.find("lab.yaml"), 8, "nowhere.yaml");
  const auto e2 = error_of(missing_world);
  EXPECT_NE(e2.find("exp.yaml:7:"), std::string::npos) << e2;
  EXPECT_NE(e2.find("nowhere.yaml"), std::string::npos) << e2;

  const auto e3 = error_of("experiment: {stack: stack.yaml}\nworlds: []\n");
  EXPECT_NE(e3.find("exp.yaml:2:"), std::string::npos) << e3;

  const auto e4 = error_of("experiment:\n  stack: stack.yaml\n  seeds: [1, 2\n");
  EXPECT_NE(e4.find("exp.yaml:"), std::string::npos) << e4;
  EXPECT_NE(e4.find("YAML syntax"), std::string::npos) << e4;

  std::string dup = kGood;
  dup.replace(dup.find("name: peral"), 11, "name: fixed");
  EXPECT_NE(error_of(dup).find("duplicate"), std::string::npos);
  EXPECT_EQ(error_of(kGood), "");
}

TEST(RunsCsv, SchemaStartsWithTheRequiredColumns) {
  const std::vector<std::string> required{"world",
                                          "platform",
                                          "trajectory",
                                          "seed",
                                          "duration_s",
                                          "completeness",
                                          "completeness_near_ground",
                                          "tracking_error_mean_m",
                                          "tracking_error_max_m",
                                          "ate_rmse_m",
                                          "energy_j",
                                          "target_detected",
                                          "target_error_m",
                                          "time_to_detect_s",
                                          "realtime_factor"};
  const auto& cols = runs_csv_columns();
  ASSERT_GE(cols.size(), required.size());
  for (std::size_t i = 0; i < required.size(); ++i) EXPECT_EQ(cols[i], required[i]) << i;
  for (const char* extra :  // PERAL's own columns come after DESIGN.md's required ones
       {"completeness_roi", "map_precision", "false_targets", "lidar_height_m"}) {
    const auto it = std::find(cols.begin(), cols.end(), extra);
    ASSERT_NE(it, cols.end()) << extra;
    EXPECT_GE(static_cast<std::size_t>(it - cols.begin()), required.size()) << extra;
  }
  EXPECT_EQ(cols[15], "status");
  EXPECT_EQ(cols[16], "reason");

  RunResult r;
  r.world = "lab";
  r.platform = "peral";
  r.trajectory = "figure8";
  r.job.seed = 3;
  r.m.status = "failed";
  r.m.reason = "component odo failed: bad, very \"bad\"";
  r.m.completeness = 0.5;
  const auto rows = parse_csv(runs_csv({r}));
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[1].size(), cols.size());
  EXPECT_EQ(rows[1][3], "3");
  EXPECT_EQ(rows[1][5], "0.50000");
  EXPECT_EQ(rows[1][9], "");  // ATE not applicable
  EXPECT_EQ(rows[1][16], r.m.reason);
}
