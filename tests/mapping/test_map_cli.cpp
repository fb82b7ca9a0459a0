// `peral map completeness` end to end (runs the built CLI; skipped if it is not built).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "peral/mapping/map_files.hpp"

namespace fs = std::filesystem;

namespace {
struct Run {
  int code;
  std::string out;
};
Run run_peral(const std::string& args) {
  const std::string bin = std::string(PERAL_BIN_DIR) + "/peral";
  const std::string log =
      (fs::temp_directory_path() / ("peral_map_cli_" + std::to_string(::getpid()) + ".log"))
          .string();
  const int rc = std::system((bin + " " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(log);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}
}  // namespace

TEST(MapCli, CompletenessOfPcdAndBtMaps) {
  if (!fs::exists(std::string(PERAL_BIN_DIR) + "/peral")) GTEST_SKIP() << "peral CLI not built";
  const fs::path dir = fs::temp_directory_path() / ("peral_map_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Reference PCD: 10 columns of 20 points, the 10 low ones below 0.25 m; map (.bt): the low ones.
  std::vector<Eigen::Vector3f> ref, low;
  for (int i = 0; i < 10; ++i)
    for (int k = 0; k < 20; ++k) {
      Eigen::Vector3f p((float(i) + 0.5f) * 0.05f, 0.025f,
                        k < 10 ? (float(k) + 0.5f) * 0.025f : 1.0f + (float(k) + 0.5f) * 0.05f);
      ref.push_back(p);
      if (k < 10) low.push_back(p);
    }
  ASSERT_TRUE(peral::mapping::write_pcd((dir / "ref.pcd").string(), ref));
  octomap::OcTree t(0.05);
  for (const auto& p : low) t.updateNode(p.x(), p.y(), p.z(), true);
  ASSERT_TRUE(peral::mapping::write_octree(t, (dir / "map.bt").string()));

  auto r =
      run_peral("map completeness " + (dir / "map.bt").string() + " " + (dir / "ref.pcd").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("resolution_m: 0.0500"), std::string::npos) << r.out;
  // Per column 5 low voxels (two points each) + 10 high ones: C = 50 / 150, near ground 50 / 50.
  EXPECT_NE(r.out.find("completeness: 0.333333"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("completeness_near_ground: 1.000000"), std::string::npos) << r.out;

  r = run_peral("map completeness " + (dir / "map.bt").string() + " " + (dir / "ref.pcd").string() +
                " --resolution 0.025");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("finer"), std::string::npos) << r.out;
  r = run_peral("map completeness " + (dir / "nope.pcd").string() + " " +
                (dir / "ref.pcd").string() + " --resolution 0.05");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  r = run_peral("map completeness " + (dir / "ref.pcd").string() + " " +
                (dir / "ref.pcd").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--resolution"), std::string::npos) << r.out;
  fs::remove_all(dir);
}
