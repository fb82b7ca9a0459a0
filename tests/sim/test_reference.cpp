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
  EXPECT_EQ(res.stations, w.stations.size());
  EXPECT_GT(res.hits, res.rays / 2);  // closed room: most rays hit
  // Floor voxels: the 8 x 6 m floor at 0.1 m is 4800 cells; most are seen.
  std::size_t floor = 0, desk = 0;
  for (const auto& p : res.voxel_points) {
    if (p.z() < 0.05) ++floor;
    if (p.z() > 0.7 && p.z() < 0.8) ++desk;
  }
  EXPECT_GT(floor, 2500u);
  EXPECT_GT(desk, 100u);
  const fs::path dir = fs::temp_directory_path() / ("peral_sim_ref_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string why;
  ASSERT_TRUE(write_pcd((dir / "lab.pcd").string(), res.voxel_points, &why)) << why;
  ASSERT_TRUE(write_octomap_bt((dir / "lab.bt").string(), res.voxel_points, cfg.resolution, &why)) << why;
  std::ifstream pcd(dir / "lab.pcd");
  std::string first;
  std::getline(pcd, first);
  EXPECT_NE(first.find("PCD"), std::string::npos);
  EXPECT_GT(fs::file_size(dir / "lab.bt"), 1000u);
  EXPECT_FALSE(write_pcd("/nonexistent/dir/x.pcd", res.voxel_points, &why));
  EXPECT_NE(why.find("/nonexistent/dir/x.pcd"), std::string::npos);
}

TEST(ReferenceScan, WorldWithoutStationsIsAnError) {
  const World w = World::parse("name: x\nfloor: {x: [0, 1], y: [0, 1]}\n", "nostations.yaml", ".");
  EXPECT_THROW((void)make_reference_scan(w, {}, 1), std::runtime_error);
}

TEST(WorldPreview, WritesAPngForEveryShippedWorld) {
  const fs::path dir = fs::temp_directory_path() / ("peral_sim_preview_test_" + std::to_string(::getpid()));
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
