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
      for (int k = 0; k < n; ++k)
        p.emplace_back((i0 + i + 0.5) * r, (j + 0.5) * r, (k0 + k + 0.5) * r);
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

namespace {
// Survey of a 4 x 3 x 2 m room whose floor, walls and ceiling lie exactly on voxel boundaries
// (z = 0, x = +-2, z = 2 at 0.1 m): points every 2 cm, labelled, heights above the floor.
SurveyReference room_survey() {
  SurveyReference s;
  auto add = [&](float x, float y, float z, SurveyCategory c) {
    s.points.emplace_back(x, y, z);
    s.category.push_back(c);
    s.height.push_back(z);
  };
  for (float x = -2.0f; x <= 2.0f; x += 0.02f)
    for (float y = -1.5f; y <= 1.5f; y += 0.02f) {
      add(x, y, 0.0f, SurveyCategory::Floor);
      add(x, y, 2.0f, SurveyCategory::Ceiling);
    }
  for (float y = -1.5f; y <= 1.5f; y += 0.02f)
    for (float z = 0.02f; z < 2.0f; z += 0.02f) {
      add(-2.0f, y, z, SurveyCategory::Wall);
      add(2.0f, y, z, SurveyCategory::Wall);
    }
  return s;
}

// A perfect map: every surveyed surface, as occupied 5 cm voxels, shifted by `d`.
VoxelSet perfect_map(const SurveyReference& s, const Eigen::Vector3f& d) {
  std::vector<Eigen::Vector3f> p;
  for (const auto& q : s.points) p.push_back(q + d);
  return VoxelSet::from_points(p, 0.05);
}
}  // namespace

TEST(CompletenessScore, PerfectMapShiftedOneCentimetreKeepsAtLeast98Percent) {
  const auto survey = room_survey();
  const CompletenessEvaluator ev(survey, 0.1);
  const auto aligned = ev.score(perfect_map(survey, Eigen::Vector3f::Zero()));
  ASSERT_TRUE(aligned.ok) << aligned.error;
  EXPECT_GE(aligned.completeness, 0.999);
  EXPECT_GE(aligned.precision, 0.999);
  for (const Eigen::Vector3f& d :
       {Eigen::Vector3f(0.01f, 0, 0), Eigen::Vector3f(0, 0, 0.01f),
        Eigen::Vector3f(0.01f, 0.01f, 0.01f), Eigen::Vector3f(-0.01f, 0, -0.01f)}) {
    const auto r = ev.score(perfect_map(survey, d));
    ASSERT_TRUE(r.ok);
    EXPECT_GE(r.completeness, 0.98) << "shift " << d.transpose();
    EXPECT_GE(r.completeness_near_ground, 0.98) << "shift " << d.transpose();
    EXPECT_GE(r.precision, 0.98) << "shift " << d.transpose();
  }
  // The exact key intersection is what grid alignment decides: shifted down and out, the floor,
  // one wall and the ceiling each move into the next voxel layer.
  const auto down = ev.score(perfect_map(survey, Eigen::Vector3f(-0.01f, 0, -0.01f)));
  EXPECT_GE(down.completeness, 0.98);
  EXPECT_LT(down.completeness_exact, 0.9);
}

TEST(CompletenessScore, RoomFillingBlobHasFullRecallButNoPrecision) {
  const auto survey = room_survey();
  const CompletenessEvaluator ev(survey, 0.1);
  std::vector<Eigen::Vector3f> blob;
  for (float x = -2.0f; x <= 2.0f; x += 0.05f)
    for (float y = -1.5f; y <= 1.5f; y += 0.05f)
      for (float z = 0.0f; z <= 2.0f; z += 0.05f) blob.emplace_back(x, y, z);
  const auto r = ev.score(VoxelSet::from_points(blob, 0.05));
  ASSERT_TRUE(r.ok);
  EXPECT_GE(r.completeness, 0.999);
  EXPECT_LT(r.precision, 0.2);  // only the shells next to the surfaces are near the survey
  const auto empty = ev.score(VoxelSet(0.05));
  EXPECT_DOUBLE_EQ(empty.completeness, 0.0);
  EXPECT_DOUBLE_EQ(empty.precision, -1.0);
}

TEST(CompletenessScore, NearGroundFollowsTheLocalFloorAndCategoriesAreCounted) {
  SurveyReference s;
  // A ramp surface rising to 0.6 m (height 0 above the local floor) and a box top 0.5 m above it.
  for (float x = 0.0f; x < 2.0f; x += 0.02f) {
    s.points.emplace_back(x, 0.0f, 0.3f * x);
    s.category.push_back(SurveyCategory::Floor);
    s.height.push_back(0.0f);
    s.points.emplace_back(x, 1.0f, 0.3f * x + 0.5f);
    s.category.push_back(SurveyCategory::Furniture);
    s.height.push_back(0.5f);
  }
  const CompletenessEvaluator ev(s, 0.1);
  std::vector<Eigen::Vector3f> seen;
  for (std::size_t i = 0; i < s.points.size(); i += 2)
    seen.push_back(s.points[i]);  // the ramp only
  const auto r = ev.score(VoxelSet::from_points(seen, 0.05));
  ASSERT_TRUE(r.ok);
  EXPECT_DOUBLE_EQ(r.completeness_near_ground, 1.0);  // the whole ramp is ground, even 0.6 m up
  EXPECT_EQ(r.reference_near_ground, r.reference_by_category[int(SurveyCategory::Floor)]);
  EXPECT_EQ(r.matched_by_category[int(SurveyCategory::Furniture)], 0u);
  EXPECT_GT(r.reference_by_category[int(SurveyCategory::Furniture)], 0u);
  EXPECT_NEAR(r.completeness, 0.5, 0.05);
}
