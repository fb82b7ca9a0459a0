#include <gtest/gtest.h>

#include "peral/mapping/completeness_evaluator.hpp"
#include "peral/mapping/occupancy_mapper.hpp"

using namespace peral::mapping;

namespace {
// n x n x n voxel centres at resolution r starting at voxel index (i0, 0, k0).
std::vector<Eigen::Vector3f> cube(int n, double r, int i0 = 0, int k0 = 0) {
  std::vector<Eigen::Vector3f> p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.emplace_back((i0 + i + 0.5) * r, (j + 0.5) * r, (k0 + k + 0.5) * r);
  return p;
}
}  // namespace

TEST(VoxelSet, KeysMatchOcTreeKeys) {
  octomap::OcTree tree(0.05);
  for (auto p : {Eigen::Vector3f(0.01f, -0.02f, 0.3f), Eigen::Vector3f(-3.21f, 7.7f, -0.04f)}) {
    std::uint64_t k;
    ASSERT_TRUE(VoxelSet::key_of(0.05, p.x(), p.y(), p.z(), k));
    EXPECT_EQ(VoxelSet::unpack(k), tree.coordToKey(p.x(), p.y(), p.z()));
  }
  std::uint64_t k;
  EXPECT_FALSE(VoxelSet::key_of(0.05, std::nan(""), 0, 0, k));
  EXPECT_FALSE(VoxelSet::key_of(0.05, 1e6, 0, 0, k));  // outside the 16-bit key range
}

TEST(Completeness, IdenticalSetsGiveOne) {
  const auto pts = cube(10, 0.05);
  CompletenessEvaluator ev(VoxelSet::from_points(pts, 0.05));
  const auto r = ev.evaluate(VoxelSet::from_points(pts, 0.05));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.reference_voxels, 1000u);
  EXPECT_EQ(r.matched_voxels, 1000u);
  EXPECT_DOUBLE_EQ(r.completeness, 1.0);
}

TEST(Completeness, DisjointSetsGiveZero) {
  CompletenessEvaluator ev(VoxelSet::from_points(cube(10, 0.05), 0.05));
  const auto r = ev.evaluate(VoxelSet::from_points(cube(10, 0.05, 20), 0.05));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.matched_voxels, 0u);
  EXPECT_DOUBLE_EQ(r.completeness, 0.0);
}

TEST(Completeness, HalfOverlapGivesHalf) {
  // Estimate = reference shifted by 5 of 10 voxels along x, plus voxels outside the reference.
  CompletenessEvaluator ev(VoxelSet::from_points(cube(10, 0.05), 0.05));
  const auto r = ev.evaluate(VoxelSet::from_points(cube(10, 0.05, 5), 0.05));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.matched_voxels, 500u);
  EXPECT_EQ(r.estimate_voxels, 1000u);
  EXPECT_DOUBLE_EQ(r.completeness, 0.5);
}

TEST(Completeness, NearGroundBandCountsOnlyLowVoxels) {
  // Reference: a 10-voxel-high column set (0..0.5 m); estimate only has the lowest 3 layers.
  const auto ref = cube(10, 0.05);
  std::vector<Eigen::Vector3f> est;
  for (const auto& p : ref)
    if (p.z() < 0.15f) est.push_back(p);
  CompletenessEvaluator ev(VoxelSet::from_points(ref, 0.05), {0.0, 0.3});
  const auto r = ev.evaluate(VoxelSet::from_points(est, 0.05));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.reference_near_ground, 600u);  // centres 0.025 .. 0.275
  EXPECT_EQ(r.matched_near_ground, 300u);
  EXPECT_DOUBLE_EQ(r.completeness_near_ground, 0.5);
  EXPECT_DOUBLE_EQ(r.completeness, 0.3);
}

TEST(Completeness, ResolutionMismatchIsRefused) {
  CompletenessEvaluator ev(VoxelSet::from_points(cube(4, 0.05), 0.05));
  const auto r = ev.evaluate(VoxelSet::from_points(cube(4, 0.1), 0.1));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("differs"), std::string::npos) << r.error;
}

TEST(Completeness, OctreeFinerThanMapIsRefusedCoarserIsRekeyed) {
  octomap::OcTree tree(0.1);
  for (const auto& p : cube(4, 0.1)) tree.updateNode(p.x(), p.y(), p.z(), true);
  VoxelSet s;
  std::string why;
  EXPECT_FALSE(VoxelSet::from_octree(tree, 0.05, s, &why));
  EXPECT_NE(why.find("finer"), std::string::npos) << why;
  ASSERT_TRUE(VoxelSet::from_octree(tree, 0.1, s, &why));
  EXPECT_EQ(s.size(), 64u);
  ASSERT_TRUE(VoxelSet::from_octree(tree, 0.2, s, &why));
  EXPECT_EQ(s.size(), 8u);  // 4x4x4 voxels of 0.1 -> 2x2x2 of 0.2
  // The evaluator on a tree at a different (coarser) resolution re-keys it.
  CompletenessEvaluator ev(VoxelSet::from_points(cube(2, 0.2), 0.2));
  const auto r = ev.evaluate(tree);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.completeness, 1.0);
}

TEST(Completeness, PrunedLeavesAreExpanded) {
  octomap::OcTree tree(0.05);
  for (const auto& p : cube(8, 0.05)) tree.updateNode(p.x(), p.y(), p.z(), true);
  for (int i = 0; i < 5; ++i)
    for (const auto& p : cube(8, 0.05)) tree.updateNode(p.x(), p.y(), p.z(), true);
  tree.prune();
  ASSERT_LT(tree.getNumLeafNodes(), 512u);  // pruned into coarser leaves
  VoxelSet s;
  ASSERT_TRUE(VoxelSet::from_octree(tree, 0.05, s, nullptr));
  EXPECT_EQ(s.size(), 512u);
}
