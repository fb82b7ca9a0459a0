// NearGroundCells: the adaptive excitation's coverage from map/octomap bytes without building the
// OcTree must equal GroundCoverage::compute on the tree those bytes describe, exactly.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <random>
#include <sstream>

#include "peral/controller/ground_coverage.hpp"
#include "peral/controller/near_ground_cells.hpp"

using namespace peral::controller;

namespace {

std::string bytes_of(const octomap::OcTree& t) {
  std::stringstream ss;
  t.writeBinaryData(ss);
  return ss.str();
}

std::optional<NearGroundCells> decode(const std::string& b, double res,
                                      const GroundCoverageConfig& cfg, std::string* why = nullptr) {
  return NearGroundCells::from_binary(reinterpret_cast<const std::uint8_t*>(b.data()), b.size(),
                                      res, cfg, why);
}

// A map like the mapper's: floor patches, low objects, walls, free space carved, pruned blocks.
octomap::OcTree random_map(double res, unsigned seed) {
  octomap::OcTree t(res);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-3.5, 3.5), z(-0.3, 1.0), u(0, 1);
  for (int i = 0; i < 20000; ++i) {
    const octomap::point3d p(float(xy(rng)), float(xy(rng)),
                             float(u(rng) < 0.6 ? 0.5 * res : z(rng)));
    t.updateNode(p, u(rng) < 0.8);
  }
  // Solid blocks: pruned occupied leaves (2, 4, 8 and 32 voxels wide) in and above the band.
  for (double x = 1.0; x < 1.0 + 32 * res; x += res)
    for (double y = -2.0; y < -2.0 + 32 * res; y += res)
      for (double zz = 0.0; zz < 32 * res; zz += res)
        t.updateNode(
            octomap::point3d(float(x + 0.5 * res), float(y + 0.5 * res), float(zz + 0.5 * res)),
            true);
  t.updateInnerOccupancy();
  t.prune();
  return t;
}

}  // namespace

TEST(NearGroundCells, CoverageEqualsTheTreesOnRandomMapsAndPoses) {
  for (double res : {0.05, 0.1}) {
    for (unsigned seed : {1u, 2u}) {
      const octomap::OcTree tree = random_map(res, seed);
      GroundCoverageConfig cfg;
      const auto cells = decode(bytes_of(tree), res, cfg);
      ASSERT_TRUE(cells);
      EXPECT_GT(cells->columns(), 1000u);
      std::mt19937 rng(seed + 10);
      std::uniform_real_distribution<double> xy(-4.0, 4.0);
      for (int i = 0; i < 30; ++i) {
        const double x = xy(rng), y = xy(rng);
        ASSERT_EQ(GroundCoverage::compute(*cells, x, y, cfg),
                  GroundCoverage::compute(tree, x, y, cfg))
            << "res " << res << " seed " << seed << " at " << x << ", " << y;
      }
      // Point queries too, at voxel centres and edges.
      for (double x = -3.0; x < 3.0; x += 0.5 * res)
        for (double y = 1.0; y < 1.3; y += 0.5 * res) {
          bool occ = false;
          for (double z = cfg.z_low + 0.5 * res; z < cfg.z_high; z += res) {
            const auto* n = tree.search(x, y, z);
            if (n && tree.isNodeOccupied(n)) occ = true;
          }
          ASSERT_EQ(cells->covered(x, y), occ) << x << ", " << y;
        }
    }
  }
}

TEST(NearGroundCells, AWholeTreeLeafBeyondTheExpansionLimitIsABox) {
  octomap::OcTree t(0.1);
  GroundCoverageConfig cfg;
  // 64 x 64 x 64 voxels (z -6.4 .. 0 m), all occupied: pruned into one 6.4 m leaf that holds the
  // band's lowest sample height (-0.05 m).
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j)
      for (int k = 0; k < 64; ++k)
        t.updateNode(octomap::OcTreeKey(std::uint16_t(32768 + i), std::uint16_t(32768 + j),
                                        std::uint16_t(32768 - 64 + k)),
                     true);
  t.updateInnerOccupancy();
  t.prune();
  const auto cells = decode(bytes_of(t), 0.1, cfg);
  ASSERT_TRUE(cells);
  EXPECT_EQ(cells->columns(), 0u);  // kept as a box, not 4096 columns
  EXPECT_TRUE(cells->covered(3.0, 3.0));
  EXPECT_FALSE(cells->covered(-0.05, 3.0));
  EXPECT_EQ(GroundCoverage::compute(*cells, 3.2, 3.2, cfg),
            GroundCoverage::compute(t, 3.2, 3.2, cfg));
}

TEST(NearGroundCells, RefusesBytesThatAreNotATree) {
  GroundCoverageConfig cfg;
  octomap::OcTree t(0.05);
  t.updateNode(octomap::point3d(0.5f, 0.5f, 0.025f), true);
  const std::string good = bytes_of(t);
  std::string why;
  EXPECT_TRUE(decode(good, 0.05, cfg, &why)) << why;
  EXPECT_FALSE(decode(good.substr(0, good.size() - 1), 0.05, cfg, &why));
  EXPECT_NE(why.find("truncated"), std::string::npos) << why;
  EXPECT_FALSE(decode(good + "x", 0.05, cfg, &why));
  EXPECT_NE(why.find("after the tree"), std::string::npos) << why;
  EXPECT_FALSE(decode("", 0.05, cfg, &why));
  EXPECT_FALSE(decode(good, 0.0, cfg, &why));
  EXPECT_FALSE(decode(good, std::nan(""), cfg, &why));
  // 16 levels of "every child inner" then one more: an inner node below depth 16.
  EXPECT_FALSE(decode(std::string(40, '\xff'), 0.05, cfg, &why));
}
