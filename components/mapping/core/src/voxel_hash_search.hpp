#pragma once
// pcl::search::Search over a grid of cubic cells: a radius query visits the cells its ball
// touches. The grid is dense (cells in one array, points sorted by cell: a row of x-neighbour
// cells is one contiguous range) when the cloud's bounding box has at most kMaxDenseCells
// cells, as the detector's box always does; otherwise a hash map of the occupied cells. The radius
// test is FLANN's (squared float distance < radius^2, radius^2 rounded to float), so
// pcl::EuclideanClusterExtraction returns with it exactly the clusters it returns with
// pcl::search::KdTree, without FLANN's kd-tree build and without the OpenMP parallel region FLANN
// opens for every single query (libgomp's fork/join cost ~7 % of a whole-stack run, in the calling
// thread: no environment setting removes it). Private to the mapping core (PCL stays out of its
// public headers).
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace peral::mapping {

class VoxelHashSearch : public pcl::search::Search<pcl::PointXYZ> {
 public:
  /// `cell` [m]: grid cell edge; radius queries are cheapest at radius <= cell (27 cells).
  explicit VoxelHashSearch(double cell, bool sorted = false);

  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override;
  /// Points with squared distance < radius^2 (FLANN's test), cloud indices; sorted by distance
  /// when constructed sorted; at most max_nn (0 = all).
  int radiusSearch(const pcl::PointXYZ& point, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn = 0) const override;
  /// Exact k nearest neighbours by a scan of every point (not on the clustering path).
  int nearestKSearch(const pcl::PointXYZ& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override;

  static constexpr std::int64_t kMaxDenseCells = 1 << 23;  ///< 32 MB of cell starts at most

 private:
  std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) const;
  std::int64_t cell_of(float v) const;
  template <class F>
  void visit(std::int64_t x0, std::int64_t x1, std::int64_t y, std::int64_t z, F&& f) const;

  double cell_;
  std::vector<int> order_;  ///< searched cloud indices, grouped by cell
  // Dense grid: cell (x, y, z) - lo_ -> c = (z * ny + y) * nx + x; its points are
  // order_[start_[c] .. start_[c + 1]). Empty when the hash map is used.
  std::int64_t lo_[3]{0, 0, 0}, n_[3]{0, 0, 0};
  std::vector<std::uint32_t> start_;
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>>
      cells_;  ///< cell -> [begin, end) in order_
};

}  // namespace peral::mapping
