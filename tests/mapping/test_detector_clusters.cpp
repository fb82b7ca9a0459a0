// EuclideanClusters (the detector's clustering) against pcl::EuclideanClusterExtraction with
// PCL's kd-tree, the reference it replaces: the same clusters, with the same indices, in the
// same order (ties of equal size included), on random points, voxel centres of synthetic
// objects, a mapped lab scene, duplicates, points off the lattice and far-apart points.
#include <gtest/gtest.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <limits>
#include <random>

#include "floor_int.hpp"
#include "peral/mapping/euclidean_clusters.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "synthetic_scene.hpp"

using peral::mapping::EuclideanClusters;
using Points = std::vector<Eigen::Vector3f>;

namespace {

std::vector<pcl::Indices> pcl_clusters(const Points& pts, double tolerance) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : pts) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  std::vector<pcl::PointIndices> out;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(1);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ec.setInputCloud(cloud);
  ec.extract(out);
  std::vector<pcl::Indices> r;
  for (auto& c : out) r.push_back(std::move(c.indices));
  return r;
}

/// Asserts equality with PCL (and, when given, which path was taken: voxel lattice or any
/// points); returns the number of clusters.
std::size_t expect_same(const Points& pts, double tolerance, double cell,
                        EuclideanClusters* reuse = nullptr, int lattice = -1) {
  const auto want = pcl_clusters(pts, tolerance);
  EuclideanClusters local(tolerance, cell);
  EuclideanClusters& ec = reuse ? *reuse : local;
  EXPECT_EQ(ec.extract(pts), want.size());
  if (lattice >= 0) {
    EXPECT_EQ(ec.lattice(), lattice == 1);
  }
  if (ec.size() != want.size()) return 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    const auto got = ec[i];
    EXPECT_EQ(pcl::Indices(got.begin(), got.end()), want[i]) << "cluster " << i;
  }
  return want.size();
}

Points random_points(std::size_t n, float size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-size / 2, size / 2);
  Points p;
  for (std::size_t i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  return p;
}

// Voxel centres (0.05 m) of two boxes and floor specks with holes, shuffled: many clusters of
// equal size (the order among them is PCL's sort's).
Points voxel_points(unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution keep(0.7), sparse(0.12);
  Points c;
  const float v = 0.05f;
  for (int i = -60; i < 60; ++i)
    for (int j = -60; j < 60; ++j)
      for (int k = 0; k < 6; ++k) {
        const bool box = (std::abs(i - 20) < 18 && std::abs(j) < 6) ||
                         (std::abs(i + 30) < 4 && std::abs(j + 30) < 4);
        const bool floor = k == 0 && !box && sparse(rng);
        if ((box && keep(rng)) || floor)
          c.emplace_back((float(i) + 0.5f) * v + 3.1f, (float(j) + 0.5f) * v - 7.3f,
                         (float(k) + 0.5f) * v);
      }
  std::shuffle(c.begin(), c.end(), rng);
  return c;
}

TEST(EuclideanClusters, RandomPointsEqualPcl) {
  EuclideanClusters reuse(0.11, 0.05);  // buffers kept between calls must not leak state
  for (const unsigned seed : {1u, 2u, 3u}) {
    for (const std::size_t n : {1u, 2u, 50u, 3000u}) {
      SCOPED_TRACE(testing::Message() << "seed " << seed << " n " << n);
      const auto pts = random_points(n, 1.0f, seed);
      expect_same(pts, 0.11, 0.05);
      expect_same(pts, 0.11, 0.05, &reuse);
      expect_same(pts, 0.05, 0.05);
      expect_same(pts, 0.3, 0.05);
      expect_same(pts, 0.11, 0.2);
    }
  }
  // Sparse: mostly singletons, hundreds of ties in size.
  EXPECT_GT(expect_same(random_points(2000, 4.0f, 9), 0.11, 0.05), 1000u);
}

TEST(EuclideanClusters, VoxelCentresEqualPclInOrder) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    const auto pts = voxel_points(seed);
    EXPECT_GT(expect_same(pts, 0.11, 0.05, nullptr, 1), 100u);
    expect_same(pts, 0.1, 0.05, nullptr, 0);   // 0.1 is a lattice distance: point pairs decide
    expect_same(pts, 0.16, 0.05, nullptr, 1);  // wider: more column offsets
    expect_same(pts, 0.04, 0.05, nullptr, 1);  // below one voxel: duplicates only
    expect_same(pts, 0.22, 0.05, nullptr, 1);  // four voxels reach
  }
}

TEST(EuclideanClusters, MappedSceneBandEqualsPcl) {
  peral::mapping::testing::Scene s;
  s.lab();
  peral::mapping::OccupancyMapper m;
  std::mt19937 rng(4);
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(-3.5, 1.5, 0.3), Eigen::Vector3d(1.5, -2, 0.3)})
    m.insert(s.scan(v, 20000, rng, -7, 52, 0.02), v.cast<float>());
  Points band;
  for (const auto& p : m.occupied_centres(Eigen::Vector3f(-8, -8, -1), Eigen::Vector3f(8, 8, 2.5)))
    if (p.z() > 0.05f && p.z() < 0.65f) band.push_back(p);
  ASSERT_GT(band.size(), 5000u);
  EXPECT_GT(expect_same(band, 0.11, 0.05, nullptr, 1), 20u);
  // The band voxels with a voxel left out of every column (a sparse, split map).
  Points sparse;
  for (std::size_t i = 0; i < band.size(); ++i)
    if (i % 3 != 0) sparse.push_back(band[i]);
  EXPECT_GT(expect_same(sparse, 0.11, 0.05, nullptr, 1), 20u);
  // A z span beyond one 64-level column mask: any-points path.
  band.emplace_back(band[0].x(), band[0].y(), band[0].z() + 4.0f);
  expect_same(band, 0.11, 0.05, nullptr, 0);
}

TEST(EuclideanClusters, DuplicatesFarPointsAndNonFinite) {
  auto pts = voxel_points(5);
  pts.resize(2000);
  for (std::size_t i = 0; i < 300; ++i) pts.push_back(pts[i * 5]);  // duplicates join
  EXPECT_GT(expect_same(pts, 0.11, 0.05, nullptr, 1), 10u);
  pts.emplace_back(400.025f, -300.025f, 0.025f);  // too wide for a dense column grid: the map
  pts.emplace_back(400.075f, -300.025f, 0.025f);
  EXPECT_GT(expect_same(pts, 0.11, 0.05, nullptr, 1), 10u);
  pts.emplace_back(4000.05f, -3000.f, 900.f);  // off the lattice
  EXPECT_GT(expect_same(pts, 0.11, 0.05, nullptr, 0), 10u);
  // Off the lattice by up to half a voxel: the searched column offsets widen.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> jitter(-0.025f, 0.025f);
  auto off = voxel_points(6);
  for (auto& p : off) p += Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng));
  EXPECT_GT(expect_same(off, 0.11, 0.05, nullptr, 0), 10u);
  // A non-finite point is a cluster of its own and joins nothing.
  EuclideanClusters ec(0.11, 0.05);
  Points nan{{0, 0, 0}, {std::numeric_limits<float>::quiet_NaN(), 0, 0}, {0.05f, 0, 0}};
  ASSERT_EQ(ec.extract(nan), 2u);
  EXPECT_EQ(ec[0].size(), 2u);
  EXPECT_EQ(ec[1].size(), 1u);
  EXPECT_EQ(ec[1][0], 1);
  EXPECT_EQ(ec.extract({}), 0u);
}

// The detector's floor without the libm call: std::floor's value everywhere it is used.
TEST(FloorInt, EqualsStdFloor) {
  for (const double t :
       {0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 1.0 - 1e-16, -1.0 + 1e-16, 2.999999, -3.000001, 12345.5,
        -12345.5, 1e15 + 0.5, -1e15 - 0.5, 4.9e-324, -4.9e-324})
    EXPECT_EQ(peral::mapping::floor_int(t), static_cast<std::int64_t>(std::floor(t))) << t;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 100000; ++i) {
    const double t = u(rng) / 0.05;
    ASSERT_EQ(peral::mapping::floor_int(t), static_cast<std::int64_t>(std::floor(t))) << t;
  }
}

}  // namespace
