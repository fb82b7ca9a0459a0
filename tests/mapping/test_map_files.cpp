#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "peral/mapping/atomic_file.hpp"
#include "peral/mapping/completeness_evaluator.hpp"
#include "peral/mapping/map_files.hpp"
#include "peral/mapping/occupancy_mapper.hpp"

using namespace peral::mapping;
namespace fs = std::filesystem;

namespace {
struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() /
          ("peral_map_test_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string operator()(const std::string& f) const { return (dir / f).string(); }
};
void write_text(const std::string& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}
}  // namespace

TEST(MapFiles, PcdAsciiWithNanAndExtraFields) {
  TempDir t;
  write_text(t("a.pcd"),
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT "
             "1 1 1 1\n"
             "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
             "0.1 0.2 0.3 7\nnan nan nan 0\n1.5 -2 0.01 3\n");
  const auto r = read_pcd(t("a.pcd"));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.non_finite, 1u);
  EXPECT_FLOAT_EQ(r.points[1].x(), 1.5f);
  EXPECT_FLOAT_EQ(r.points[1].z(), 0.01f);
}

TEST(MapFiles, PcdBinaryRoundTripAndDoubleFields) {
  TempDir t;
  std::vector<Eigen::Vector3f> pts{{1, 2, 3}, {-0.5f, 0.25f, 0}};
  ASSERT_TRUE(write_pcd(t("b.pcd"), pts));
  auto r = read_pcd(t("b.pcd"));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points[0], pts[0]);
  EXPECT_EQ(r.points[1], pts[1]);
  // Binary with double x y z and a padding field.
  {
    std::ofstream o(t("d.pcd"), std::ios::binary);
    o << "VERSION .7\nFIELDS pad x y z\nSIZE 4 8 8 8\nTYPE U F F F\nCOUNT 1 1 1 1\nWIDTH 1\nHEIGHT "
         "1\nPOINTS 1\nDATA binary\n";
    const std::uint32_t pad = 0;
    const double xyz[3] = {4.0, 5.0, 6.0};
    o.write(reinterpret_cast<const char*>(&pad), 4);
    o.write(reinterpret_cast<const char*>(xyz), 24);
  }
  r = read_pcd(t("d.pcd"));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.points.at(0), Eigen::Vector3f(4, 5, 6));
}

TEST(MapFiles, BadPcdsGiveClearErrors) {
  TempDir t;
  write_text(t("noz.pcd"),
             "VERSION .7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS "
             "1\nDATA ascii\n1 2\n");
  auto r = read_pcd(t("noz.pcd"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("missing field 'z'"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("noz.pcd"), std::string::npos) << r.error;
  write_text(t("short.pcd"),
             "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 10\nHEIGHT "
             "1\nPOINTS 10\nDATA binary\nabc");
  r = read_pcd(t("short.pcd"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("truncated"), std::string::npos) << r.error;
  write_text(t("comp.pcd"),
             "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT "
             "1\nPOINTS 1\nDATA binary_compressed\n");
  r = read_pcd(t("comp.pcd"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("binary_compressed"), std::string::npos) << r.error;
}

TEST(MapFiles, ReferenceMissingEmptyOrNotAMap) {
  TempDir t;
  auto r = load_voxel_set(t("nope.bt"), 0.05);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("does not exist"), std::string::npos) << r.error;
  write_text(t("empty.pcd"), "");
  r = load_voxel_set(t("empty.pcd"), 0.05);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("is empty"), std::string::npos) << r.error;
  write_text(t("junk.bt"), "hello, I am a text file\n");
  r = load_voxel_set(t("junk.bt"), 0.05);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("not a map"), std::string::npos) << r.error;
  write_text(t("trunc.bt"),
             "# Octomap OcTree binary file\nid OcTree\nsize 100\nres 0.05\ndata\n\x01\x02");
  r = load_voxel_set(t("trunc.bt"), 0.05);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("trunc.bt"), std::string::npos) << r.error;
  write_text(t("nopts.pcd"),
             "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT "
             "1\nPOINTS 0\nDATA ascii\n");
  r = load_voxel_set(t("nopts.pcd"), 0.05);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no (finite) points"), std::string::npos) << r.error;
  // A PCD without a resolution cannot be keyed.
  std::vector<Eigen::Vector3f> pts{{1, 2, 3}};
  ASSERT_TRUE(write_pcd(t("one.pcd"), pts));
  r = load_voxel_set(t("one.pcd"), 0.0);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("resolution"), std::string::npos) << r.error;
}

TEST(MapFiles, OctreeSaveIsAtomicAndReadable) {
  TempDir t;
  OccupancyMapper m;
  for (int i = 0; i < 50; ++i) m.tree().updateNode(0.05 * i, 0.0, 0.0, true);
  ASSERT_TRUE(write_octree(m.tree(), t("m.bt")));
  auto r = load_voxel_set(t("m.bt"), 0.0);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.native_resolution, 0.05);
  EXPECT_EQ(r.voxels.size(), 50u);
  // A writer failing mid-way leaves the previous file intact and no temp file behind.
  const auto before = fs::file_size(t("m.bt"));
  std::string why;
  EXPECT_FALSE(write_atomically(
      t("m.bt"),
      [](std::ostream& o) {
        o << "partial";
        return false;
      },
      &why));
  EXPECT_EQ(fs::file_size(t("m.bt")), before);
  std::size_t files = 0;
  for (auto& e : fs::directory_iterator(t.dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1u);
  EXPECT_TRUE(load_voxel_set(t("m.bt"), 0.0).ok);
  // Unwritable location: clear error.
  EXPECT_FALSE(write_octree(m.tree(), t("no/such/dir/m.bt"), &why));
  EXPECT_NE(why.find("cannot open"), std::string::npos) << why;
}

// write_octree writes exactly OcTree::writeBinaryConst's file: header and data, empty and
// pruned trees, resolutions that print with many digits.
TEST(MapFiles, OctreeFileHasWriteBinaryConstsBytes) {
  TempDir t;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> c(-3.0, 3.0), u(0, 1);
  for (const double res : {0.05, 0.1, 0.0123456789}) {
    for (const int n : {0, 2000}) {
      octomap::OcTree tree(res);
      for (int i = 0; i < n; ++i)
        tree.updateNode(octomap::point3d(float(c(rng)), float(c(rng)), float(0.3 * c(rng))),
                        u(rng) < 0.6);
      for (int i = 0; i < 8; ++i)  // a block that prunes
        for (int j = 0; j < 8 && n > 0; ++j)
          for (int k = 0; k < 8; ++k)
            tree.updateNode(octomap::OcTreeKey(std::uint16_t(32768 + i), std::uint16_t(32768 + j),
                                               std::uint16_t(32768 + k)),
                            true);
      tree.prune();
      ASSERT_TRUE(write_octree(tree, t("ours.bt")));
      ASSERT_TRUE(tree.writeBinaryConst(t("octomap.bt")));
      std::ifstream a(t("ours.bt"), std::ios::binary), b(t("octomap.bt"), std::ios::binary);
      const std::string x((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>()),
          y((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
      EXPECT_GT(y.size(), 60u);
      EXPECT_EQ(x, y) << "res " << res << ", " << n << " random updates";
    }
  }
}

// Real data nobody on the project made: two consecutive outdoor scans with a known relative pose.
TEST(MapFiles, RealScanPairReadsAndAlignedScoresHigher) {
  const std::string dir = PERAL_SOURCE_DIR "/../shared/data/real_scan_pair/";
  if (!fs::exists(dir + "251370668.pcd")) GTEST_SKIP() << "no " << dir << " (shared data absent)";
  const auto target = read_pcd(dir + "251370668.pcd");
  const auto source = read_pcd(dir + "251371071.pcd");
  ASSERT_TRUE(target.ok) << target.error;
  ASSERT_TRUE(source.ok) << source.error;
  EXPECT_EQ(target.points.size() + target.non_finite, 69088u);
  Eigen::Matrix4f T;
  std::ifstream rel(dir + "relative.txt");
  for (int i = 0; i < 16; ++i) rel >> T(i / 4, i % 4);
  ASSERT_TRUE(rel) << "relative.txt unreadable";
  std::vector<Eigen::Vector3f> aligned;
  for (const auto& p : source.points)
    aligned.push_back(T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>());
  // C of the source against the target as reference, at 0.2 m: aligned > raw.
  CompletenessEvaluator ev(VoxelSet::from_points(target.points, 0.2), {-10.0, 10.0});
  const auto raw = ev.evaluate(VoxelSet::from_points(source.points, 0.2));
  const auto good = ev.evaluate(VoxelSet::from_points(aligned, 0.2));
  ASSERT_TRUE(raw.ok && good.ok);
  EXPECT_GT(good.completeness, raw.completeness + 0.05)
      << good.completeness << " vs " << raw.completeness;
  EXPECT_GT(good.completeness, 0.3);
}
