// VoxelHashSearch (the detector's neighbour search) against PCL's kd-tree: the same radius
// neighbours, the same k nearest, and the same Euclidean clusters in the same order.
#include <gtest/gtest.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <random>

#include "voxel_hash_search.hpp"

using peral::mapping::VoxelHashSearch;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace {

Cloud::Ptr random_cloud(std::size_t n, float size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-size / 2, size / 2);
  auto c = std::make_shared<Cloud>();
  for (std::size_t i = 0; i < n; ++i) c->push_back(pcl::PointXYZ(u(rng), u(rng), u(rng)));
  return c;
}

// Voxel centres (0.05 m) of a few boxes and a floor patch with holes: what the detector sees.
Cloud::Ptr voxel_cloud(unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution keep(0.7), sparse(0.12);
  auto c = std::make_shared<Cloud>();
  const float v = 0.05f;
  for (int i = -60; i < 60; ++i)
    for (int j = -60; j < 60; ++j)
      for (int k = 0; k < 6; ++k) {
        const bool box = (std::abs(i - 20) < 18 && std::abs(j) < 6) ||
                         (std::abs(i + 30) < 4 && std::abs(j + 30) < 4);
        const bool floor = k == 0 && !box && sparse(rng);  // scattered small clusters
        if ((box && keep(rng)) || floor)
          c->push_back(pcl::PointXYZ((float(i) + 0.5f) * v + 3.1f, (float(j) + 0.5f) * v - 7.3f,
                                     (float(k) + 0.5f) * v));
      }
  std::shuffle(c->points.begin(), c->points.end(), rng);
  return c;
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(VoxelHashSearch, RadiusNeighboursEqualTheKdTrees) {
  for (const double radius : {0.11, 0.05, 0.3, -1.0}) {
    const auto cloud = random_cloud(3000, 1.0f, 7);
    if (radius < 0)
      cloud->push_back(
          pcl::PointXYZ(4000.f, -3000.f, 900.f));  // too wide for the dense grid: hash map
    const double r = radius < 0 ? 0.11 : radius;
    pcl::search::KdTree<pcl::PointXYZ> kd(false);
    kd.setInputCloud(cloud);
    VoxelHashSearch grid(0.11);
    grid.setInputCloud(cloud);
    pcl::Indices a, b;
    std::vector<float> da, db;
    std::size_t total = 0;
    for (std::size_t i = 0; i < cloud->size(); ++i) {
      kd.radiusSearch((*cloud)[i], r, a, da);
      grid.radiusSearch((*cloud)[i], r, b, db);
      ASSERT_EQ(sorted(a), sorted(b)) << "point " << i << " radius " << radius;
      total += b.size();
    }
    EXPECT_GT(total, cloud->size());  // the queries found neighbours besides themselves
  }
}

TEST(VoxelHashSearch, SortedResultsMaxNnAndNearestK) {
  const auto cloud = random_cloud(2000, 1.0f, 3);
  pcl::search::KdTree<pcl::PointXYZ> kd(true);
  kd.setInputCloud(cloud);
  VoxelHashSearch grid(0.1, true);
  grid.setInputCloud(cloud);
  pcl::Indices a, b;
  std::vector<float> da, db;
  const pcl::PointXYZ q(0.05f, -0.1f, 0.2f);
  ASSERT_GT(grid.radiusSearch(q, 0.15, b, db), 3);
  EXPECT_TRUE(std::is_sorted(db.begin(), db.end()));
  kd.radiusSearch(q, 0.15, a, da);
  EXPECT_EQ(a, b);
  EXPECT_EQ(grid.radiusSearch(q, 0.15, b, db, 3), 3);
  EXPECT_EQ(b, pcl::Indices(a.begin(), a.begin() + 3));
  kd.nearestKSearch(q, 5, a, da);
  EXPECT_EQ(grid.nearestKSearch(q, 5, b, db), 5);
  EXPECT_EQ(a, b);
  EXPECT_EQ(da, db);
}

TEST(VoxelHashSearch, IndicesRestrictTheSearch) {
  const auto cloud = random_cloud(500, 0.4f, 5);
  auto idx = std::make_shared<pcl::Indices>();
  for (int i = 0; i < 500; i += 3) idx->push_back(i);
  VoxelHashSearch grid(0.1);
  grid.setInputCloud(cloud, idx);
  pcl::Indices b;
  std::vector<float> db;
  ASSERT_GT(grid.radiusSearch(pcl::PointXYZ(0, 0, 0), 0.3, b, db), 0);
  for (const int i : b) EXPECT_EQ(i % 3, 0);
}

TEST(VoxelHashSearch, EuclideanClustersEqualTheKdTreesInOrder) {
  for (const unsigned seed : {1u, 2u}) {
    const auto cloud = voxel_cloud(seed);
    auto cluster = [&](pcl::search::Search<pcl::PointXYZ>::Ptr search) {
      std::vector<pcl::PointIndices> out;
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
      ec.setClusterTolerance(0.11);
      ec.setMinClusterSize(1);
      ec.setMaxClusterSize(std::numeric_limits<int>::max());
      ec.setSearchMethod(search);
      ec.setInputCloud(cloud);
      ec.extract(out);
      return out;
    };
    const auto a = cluster(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
    const auto b = cluster(std::make_shared<VoxelHashSearch>(0.11));
    ASSERT_GT(a.size(), 100u);  // two boxes and many floor specks, many of equal size
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_EQ(a[i].indices, b[i].indices) << "cluster " << i;
  }
}

}  // namespace
