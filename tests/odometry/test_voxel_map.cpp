// Voxel map: k-NN agrees with brute force inside the searched neighbourhood; pruning bounds it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>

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
  VoxelDownsample off(0.0);  // no downsampling: every finite point, even 1e30 m, but no NaN/inf
  off.apply(pts, keep);
  EXPECT_EQ(keep, (std::vector<std::uint32_t>{0, 2, 3, 5}));
  EXPECT_EQ(off.refused(), 2u);
}

namespace {

// The search as first written: the 7 voxels in their fixed order (centre, then faces), each
// voxel's points in insertion order, an insertion sort that keeps the earlier of equal distances.
VoxelMap::Knn reference_knn(const std::vector<Eigen::Vector3f>& inserted, float res,
                            const Eigen::Vector3f& q, int k, float max_d2) {
  const auto cell = [&](const Eigen::Vector3f& p) {
    std::array<int, 3> c{};
    VoxelMap::voxel_coords(p, 1.0f / res, c);
    return c;
  };
  const std::array<int, 3> cq = cell(q);
  const int order[7][3] = {{0, 0, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1},
                           {0, 0, 1}, {0, 1, 0},  {1, 0, 0}};
  VoxelMap::Knn out;
  for (const auto& o : order)
    for (const auto& p : inserted) {
      const std::array<int, 3> cp = cell(p);
      if (cp[0] != cq[0] + o[0] || cp[1] != cq[1] + o[1] || cp[2] != cq[2] + o[2]) continue;
      const float d2 = (p - q).squaredNorm();
      if (d2 > max_d2 || (out.n == k && d2 >= out.d2[k - 1])) continue;
      int j = out.n < k ? out.n++ : k - 1;
      while (j > 0 && out.d2[j - 1] > d2) {
        out.d2[j] = out.d2[j - 1];
        out.pts[j] = out.pts[j - 1];
        --j;
      }
      out.d2[j] = d2;
      out.pts[j] = p;
    }
  return out;
}

}  // namespace

// On a lattice of 1/8 m (exact in floats) queried at lattice and half-lattice points, many
// neighbours are at exactly equal distances: the search must return the same points in the same
// order as the plain scan (the plane fit sums them in that order).
TEST(VoxelMap, KnnKeepsTheScanOrderOfEqualDistances) {
  std::vector<Eigen::Vector3f> pts;
  for (int x = -8; x < 8; ++x)
    for (int y = -8; y < 8; ++y)
      for (int z = -4; z < 4; ++z) pts.push_back(Eigen::Vector3i(x, y, z).cast<float>() * 0.125f);
  std::mt19937 rng(11);
  std::shuffle(pts.begin(), pts.end(), rng);
  VoxelMapConfig cfg;
  cfg.max_points_per_voxel = 1000;  // 64 per voxel: two chained blocks
  cfg.min_point_dist = 0.0;
  VoxelMap map(cfg);
  map.insert(pts);
  ASSERT_EQ(map.num_points(), pts.size());
  std::uniform_int_distribution<int> u(-14, 14), uz(-6, 6);
  VoxelMap::Knn nn;
  int ties = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3f q = Eigen::Vector3i(u(rng), u(rng), uz(rng)).cast<float>() * 0.0625f;
    for (int k : {1, 3, 5, 8})
      for (float max_d2 : {0.05f, 0.3f, 1.0f}) {
        map.knn(q, k, max_d2, nn);
        const VoxelMap::Knn ref = reference_knn(pts, 0.5f, q, k, max_d2);
        ASSERT_EQ(nn.n, ref.n) << q.transpose() << " k " << k;
        for (int j = 0; j < nn.n; ++j) {
          ASSERT_EQ(nn.d2[j], ref.d2[j]) << q.transpose() << " k " << k << " rank " << j;
          ASSERT_EQ(nn.pts[j], ref.pts[j]) << q.transpose() << " k " << k << " rank " << j;
          if (j > 0 && nn.d2[j] == nn.d2[j - 1]) ++ties;
        }
      }
  }
  EXPECT_GT(ties, 1000) << "the lattice should produce equal distances";
}

// Blocks of pruned voxels are reused: after pruning one region and filling another, every
// search equals that of a map that only ever held what is left (chained blocks: cap 40 > 32).
TEST(VoxelMap, PrunedBlocksAreReusedWithoutChangingResults) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-2, 2);
  auto cloud = [&](float cx, int n) {
    std::vector<Eigen::Vector3f> v(static_cast<std::size_t>(n));
    for (auto& p : v) p = {cx + u(rng), u(rng), 0.5f * u(rng)};
    return v;
  };
  const auto far = cloud(100.f, 20000), near = cloud(0.f, 20000), later = cloud(3.f, 20000);
  VoxelMapConfig cfg;
  cfg.max_points_per_voxel = 40;
  cfg.min_point_dist = 0.02;
  cfg.radius = 20.0;
  VoxelMap a(cfg), b(cfg);
  a.insert(far);
  a.insert(near);
  EXPECT_GT(a.prune({0, 0, 0}), 0u);
  a.insert(later);
  b.insert(near);
  b.insert(later);
  EXPECT_EQ(a.num_voxels(), b.num_voxels());
  EXPECT_EQ(a.num_points(), b.num_points());
  EXPECT_LE(a.memory_bytes(), 2 * b.memory_bytes()) << "pruned blocks reused, not leaked";
  VoxelMap::Knn na, nb;
  for (const auto& q : cloud(1.5f, 2000)) {
    a.knn(q, 5, 1.0f, na);
    b.knn(q, 5, 1.0f, nb);
    ASSERT_EQ(na.n, nb.n);
    for (int j = 0; j < na.n; ++j) ASSERT_EQ(na.pts[j], nb.pts[j]);
  }
}

// The table starts small and grows with the voxels of a frame: the kept points are still the
// first of each voxel, in input order.
TEST(VoxelDownsample, KeepsTheFirstPointPerVoxelAcrossTableGrowth) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-20, 20);
  VoxelDownsample ds(0.4);
  std::vector<std::uint32_t> keep;
  for (int n : {100000, 500, 30000}) {
    std::vector<Eigen::Vector3f> pts(static_cast<std::size_t>(n));
    for (auto& p : pts) p = {u(rng), u(rng), 0.1f * u(rng)};
    ds.apply(pts, keep);
    std::set<std::array<int, 3>> seen;
    std::vector<std::uint32_t> expect;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      std::array<int, 3> c{};
      ASSERT_TRUE(VoxelMap::voxel_coords(pts[i], 1.0f / 0.4f, c));
      if (seen.insert(c).second) expect.push_back(i);
    }
    EXPECT_EQ(keep, expect) << n << " points";
  }
}
