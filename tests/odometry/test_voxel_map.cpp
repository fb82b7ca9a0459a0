// Voxel map: k-NN agrees with brute force inside the searched neighbourhood; pruning bounds it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "peral/odometry/voxel_downsample.hpp"
#include "peral/odometry/voxel_map.hpp"

using namespace peral::odometry;

TEST(VoxelMap, KnnMatchesBruteForceWithinOneVoxel) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-5, 5);
  std::vector<Eigen::Vector3f> pts(20000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  VoxelMap map({1.0, 1000, 0.0, 100, 27});
  map.insert(pts);
  EXPECT_EQ(map.num_points(), pts.size());
  VoxelMap::Knn nn;
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3f c(u(rng), u(rng), u(rng));
    map.knn(c, 5, 1.0f, nn);  // radius 1 = one voxel: the 27-neighbourhood is exact
    std::vector<float> d2;
    for (const auto& p : pts) d2.push_back((p - c).squaredNorm());
    std::sort(d2.begin(), d2.end());
    int expect = 0;
    while (expect < 5 && d2[expect] <= 1.0f) ++expect;
    ASSERT_EQ(nn.n, expect);
    for (int i = 0; i < nn.n; ++i) EXPECT_FLOAT_EQ(nn.d2[i], d2[i]);
  }
}

// The search skips neighbour voxels that cannot hold a result point (their box lies farther
// than the current k-th distance): the result must be exactly that of scanning every point of
// the 7 voxels (default neighbourhood, 0.5 m voxels, 1 m search radius as in the odometry).
TEST(VoxelMap, KnnEqualsAScanOfTheSevenVoxels) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-4, 4);
  std::vector<Eigen::Vector3f> pts(30000);
  for (auto& p : pts) p = {u(rng), u(rng), 0.25f * u(rng)};
  VoxelMapConfig cfg;
  cfg.max_points_per_voxel = 1000;
  cfg.min_point_dist = 0.0;
  VoxelMap map(cfg);
  map.insert(pts);
  ASSERT_EQ(map.num_points(), pts.size());
  const float inv = 1.0f / static_cast<float>(cfg.resolution);
  auto cell = [&](const Eigen::Vector3f& p) {
    return Eigen::Vector3i(int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)),
                           int(std::floor(p.z() * inv)));
  };
  VoxelMap::Knn nn;
  for (int q = 0; q < 400; ++q) {
    const Eigen::Vector3f c(u(rng), u(rng), 0.25f * u(rng));
    for (int k : {1, 5, 8}) {
      map.knn(c, k, 1.0f, nn);
      std::vector<float> d2;
      for (const auto& p : pts)
        if ((cell(p) - cell(c)).cwiseAbs().sum() <= 1 && (p - c).squaredNorm() <= 1.0f)
          d2.push_back((p - c).squaredNorm());
      std::sort(d2.begin(), d2.end());
      ASSERT_EQ(nn.n, std::min<int>(k, static_cast<int>(d2.size())));
      for (int i = 0; i < nn.n; ++i) {
        ASSERT_EQ(nn.d2[i], d2[i]) << "query " << q << " k " << k << " rank " << i;
        ASSERT_EQ((nn.pts[i] - c).squaredNorm(), nn.d2[i]);
      }
    }
  }
}

TEST(VoxelMap, PerVoxelCapAndMinDistance) {
  VoxelMap map({1.0, 3, 0.2, 100, 7});
  map.insert({{0.1f, 0.1f, 0.1f},
              {0.15f, 0.1f, 0.1f},
              {0.5f, 0.5f, 0.5f},
              {0.9f, 0.9f, 0.9f},
              {0.1f, 0.9f, 0.1f}});
  EXPECT_EQ(map.num_voxels(), 1u);
  EXPECT_EQ(map.num_points(), 3u);  // one too close, one over the cap
}

TEST(VoxelMap, PruneKeepsOnlyTheRadius) {
  VoxelMap map({0.5, 10, 0.0, 10.0, 7});
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 100; ++i) pts.push_back({static_cast<float>(i), 0.f, 0.f});
  map.insert(pts);
  EXPECT_EQ(map.num_voxels(), 100u);
  EXPECT_EQ(map.prune({50, 0, 0}), 80u);  // voxel centres i+0.25 within 10 m: i = 40..59
  EXPECT_EQ(map.num_voxels(), 20u);
  VoxelMap::Knn nn;
  map.knn({50.2f, 0, 0}, 1, 1.0f, nn);
  ASSERT_EQ(nn.n, 1);
  EXPECT_FLOAT_EQ(nn.pts[0].x(), 50.f);
  map.knn({10.f, 0, 0}, 1, 1.0f, nn);
  EXPECT_EQ(nn.n, 0);
}

TEST(VoxelDownsample, OnePointPerVoxel) {
  VoxelDownsample ds(1.0);
  std::vector<Eigen::Vector3f> pts{
      {0.1f, 0.1f, 0.1f}, {0.9f, 0.2f, 0.3f}, {1.1f, 0.1f, 0.1f}, {-0.1f, 0.f, 0.f}};
  std::vector<std::uint32_t> keep;
  ds.apply(pts, keep);
  EXPECT_EQ(keep, (std::vector<std::uint32_t>{0, 2, 3}));
  ds.apply(pts, keep);  // reuse of the table between frames
  EXPECT_EQ(keep.size(), 3u);
}

// Points from outside (a hostile lidar/points sample): non-finite, 1e30 m, or so far that the
// 21-bit key would wrap onto the voxel at the origin. Each is refused and counted; none reaches
// a float -> int conversion (undefined for these values) or takes a near voxel's place.
TEST(VoxelMap, PointsWithoutAKeyAreRefusedAndCounted) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float res = 0.5f;
  const float edge = static_cast<float>(VoxelMap::kKeyRange) * res;  // 524287.5 m: no key
  VoxelMap map({res, 20, 0.0, 1e9, 7});
  const std::vector<Eigen::Vector3f> hostile{
      {nan, 0, 0},
      {0, inf, 0},
      {0, 0, -inf},
      {1e30f, 0, 0},
      {0, -1e30f, 0},
      {edge, 0, 0},
      {0, 0, -edge},
      {2097152.0f * res + 0.1f, 0.1f, 0.1f},  // 2^21 voxels: its wrapped key is the origin's
  };
  map.insert(hostile);
  EXPECT_EQ(map.num_points(), 0u);
  EXPECT_EQ(map.num_voxels(), 0u);
  EXPECT_EQ(map.refused_points(), hostile.size());

  // Just inside the range: kept, and only its own neighbours find it.
  const Eigen::Vector3f far(edge - res, 0.1f, 0.1f);
  map.insert({{0.1f, 0.1f, 0.1f}, far});
  EXPECT_EQ(map.num_points(), 2u);
  EXPECT_EQ(map.num_voxels(), 2u);
  EXPECT_EQ(map.refused_points(), hostile.size());
  VoxelMap::Knn nn;
  map.knn({0.1f, 0.1f, 0.2f}, 8, 1.0f, nn);
  ASSERT_EQ(nn.n, 1);
  EXPECT_FLOAT_EQ(nn.pts[0].x(), 0.1f);
  map.knn(far, 8, 1.0f, nn);
  ASSERT_EQ(nn.n, 1);
  EXPECT_FLOAT_EQ(nn.pts[0].x(), far.x());
  for (const auto& q : hostile) {  // a query without a key finds nothing
    map.knn(q, 8, 1e30f, nn);
    EXPECT_EQ(nn.n, 0) << q.transpose();
  }
  map.clear();
  EXPECT_EQ(map.refused_points(), hostile.size()) << "counted since construction";
}

TEST(VoxelDownsample, PointsWithoutAVoxelAreDroppedAndCounted) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  VoxelDownsample ds(0.4);
  const std::vector<Eigen::Vector3f> pts{{0.1f, 0.1f, 0.1f},
                                         {nan, 0, 0},
                                         {0, 1e30f, 0},
                                         {5.f, 0, 0},
                                         {0, 0, -std::numeric_limits<float>::infinity()},
                                         {838860.9f, 0.1f, 0.1f}};  // 2^21 voxels of 0.4 m
  std::vector<std::uint32_t> keep;
  ds.apply(pts, keep);
  EXPECT_EQ(keep, (std::vector<std::uint32_t>{0, 3}));
  EXPECT_EQ(ds.refused(), 4u);
  ds.apply(pts, keep);
  EXPECT_EQ(ds.refused(), 8u);
}
