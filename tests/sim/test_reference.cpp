// Reference scan (terrestrial scanner stand-in) and the world preview picture.
#include <unistd.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "peral/sim/reference_scan.hpp"
#include "peral/sim/world_preview.hpp"

using namespace peral::sim;
namespace fs = std::filesystem;

TEST(ReferenceScan, LabScanCoversFloorWallsAndFurniture) {
  const World w = World::load(World::resolve("lab"));
  ReferenceScanConfig cfg;
  cfg.resolution = 0.1;
  cfg.angular_step_deg = 0.4;  // coarse for test speed
  const auto res = make_reference_scan(w, cfg, 1);
  EXPECT_GT(res.stations.size(), w.stations.size());  // plus grid stations on the free floor
  ASSERT_EQ(res.labels.size(), res.voxel_points.size());
  ASSERT_EQ(res.heights.size(), res.voxel_points.size());
  EXPECT_GT(res.hits, res.rays / 2);  // closed room: most rays hit
  // Floor voxels: the 8 x 6 m floor at 0.1 m is 4800 cells; most are seen.
  std::size_t floor = 0, desk = 0;
  for (const auto& p : res.voxel_points) {
    if (p.z() < 0.05) ++floor;
    if (p.z() > 0.7 && p.z() < 0.8) ++desk;
  }
  EXPECT_GT(floor, 2500u);
  EXPECT_GT(desk, 100u);
  const fs::path dir =
      fs::temp_directory_path() / ("peral_sim_ref_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string why;
  ASSERT_TRUE(write_pcd((dir / "lab.pcd").string(), res.voxel_points, &why)) << why;
  ASSERT_TRUE(write_octomap_bt((dir / "lab.bt").string(), res.voxel_points, cfg.resolution, &why))
      << why;
  std::ifstream pcd(dir / "lab.pcd");
  std::string first;
  std::getline(pcd, first);
  EXPECT_NE(first.find("PCD"), std::string::npos);
  EXPECT_GT(fs::file_size(dir / "lab.bt"), 1000u);
  EXPECT_FALSE(write_pcd("/nonexistent/dir/x.pcd", res.voxel_points, &why));
  EXPECT_NE(why.find("/nonexistent/dir/x.pcd"), std::string::npos);
}

TEST(ReferenceScan, WorldWithoutStationsIsAnErrorUnlessATripodFits) {
  const World w = World::parse("name: x\nfloor: {x: [0, 1], y: [0, 1]}\n", "nostations.yaml", ".");
  ReferenceScanConfig cfg;
  cfg.auto_stations = false;
  EXPECT_THROW((void)make_reference_scan(w, cfg, 1), std::runtime_error);
  cfg.auto_stations = true;
  cfg.resolution = 0.2;
  cfg.angular_step_deg = 2.0;
  cfg.surface_coverage = false;
  EXPECT_EQ(make_reference_scan(w, cfg, 1).stations.size(), 1u);  // one grid station in the open
}

// A world file is outside input: its size must not decide whether the machine survives. Over a
// budget the scan stops before casting, naming the file, the numbers and what to change.
TEST(ReferenceScan, AWorldTooLargeForTheBudgetIsRefusedBeforeAnyRayIsCast) {
  const auto world = [](const std::string& half) {
    return World::parse("name: big\nfloor: {x: [-" + half + ", " + half + "], y: [-" + half + ", " +
                            half + "]}\nceiling: 3\nboundary_walls: {height: 3, thickness: 0.15}\n",
                        "big.yaml", ".");
  };
  const ReferenceScanConfig cfg;  // resolution 0.05, 4 m station grid
  const auto refused_with = [](const World& w, const ReferenceScanConfig& c,
                               const std::string& what) {
    try {
      (void)plan_reference_scan(w, c);
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("big.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      return true;
    }
    return false;
  };
  const auto refused = [&](const World& w, const std::string& what) {
    return refused_with(w, cfg, what);
  };
  // 100 x 100 km: 6.25e8 grid places (this cast station candidates for minutes).
  EXPECT_TRUE(refused(world("50000"), "max_grid_stations"));
  // 100 x 100 m (200 x 200 m ran out of 4 GB after 55 s): 676 stations, 4.6e9 rays; with a coarse
  // angular step, still 2e4 m^2 of floor and ceiling at 0.0125 m.
  EXPECT_TRUE(refused(world("50"), "max_rays"));
  EXPECT_THROW((void)make_reference_scan(world("50"), cfg, 1), std::runtime_error);
  auto coarse = cfg;
  coarse.angular_step_deg = 1.0;
  EXPECT_TRUE(refused_with(world("50"), coarse, "max_survey_points"));
  // The shipped worlds at the default resolution are at least 3x inside every budget.
  for (const char* name : {"lab", "corridor", "tactical"}) {
    const auto p = plan_reference_scan(World::load(World::resolve(name)), cfg);
    EXPECT_LT(p.rays * 3, cfg.max_rays) << name << " " << p.rays;
    EXPECT_LT(p.survey_points_est * 3, cfg.max_survey_points) << name << " " << p.survey_points_est;
    EXPECT_GT(p.survey_points_est, 1e5) << name;  // the estimate is of the right kind
  }
}

TEST(ReferenceScan, LabelsHeightsAndWhatTheSurveyCannotSee) {
  // Floor points have height ~0 above the local floor, the ramp's top surface too (it is ground);
  // the floor under the lab's desks is only seen obliquely, so the survey misses some surface.
  const World w = World::load(World::resolve("tactical"));
  ReferenceScanConfig cfg;
  cfg.resolution = 0.2;
  cfg.angular_step_deg = 1.0;
  const auto res = make_reference_scan(w, cfg, 1);
  std::size_t floor = 0, floor_low = 0, ramp_top = 0, ramp_top_low = 0, targets = 0;
  for (std::size_t i = 0; i < res.voxel_points.size(); ++i) {
    const auto& p = res.voxel_points[i];
    if (res.labels[i] == 0) {
      ++floor;
      floor_low += std::abs(res.heights[i]) < 0.05f;
      if (p.z() > 0.2f)
        ++ramp_top, ramp_top_low += std::abs(res.heights[i]) < 0.05f;  // top or sides
    }
    targets += res.labels[i] == 5;
  }
  EXPECT_GT(floor, 1000u);
  EXPECT_GT(double(floor_low), 0.5 * double(floor));
  EXPECT_GT(ramp_top, 20u);       // the ramp (slope, platform, sides), 0.2-0.6 m up
  EXPECT_GT(ramp_top_low, 100u);  // its walkable surface is ground: height ~0 above it
  EXPECT_GT(targets, 5u);         // the lying dummy
  EXPECT_GT(res.surface_surveyed, 0.5);
  EXPECT_LT(res.surface_surveyed, 1.0);
  // A far less sensitive scanner (the MID360's 40 m at 10 %) loses grazing floor returns.
  cfg.range_at_10pct = 4.0;
  EXPECT_GT(make_reference_scan(w, cfg, 1).too_weak, res.too_weak);
}

TEST(WorldPreview, WritesAPngForEveryShippedWorld) {
  const fs::path dir =
      fs::temp_directory_path() / ("peral_sim_preview_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"lab", "corridor", "tactical"}) {
    const World w = World::load(World::resolve(name));
    const fs::path out = dir / (std::string(name) + ".png");
    std::string why;
    PreviewConfig cfg;
    cfg.pixel = 0.05;
    ASSERT_TRUE(write_world_preview(w, out.string(), cfg, &why)) << why;
    std::ifstream in(out, std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG") << name;
  }
}
