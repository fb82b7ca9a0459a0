#pragma once
// Euclidean clustering of points (the detector's band voxels): the connected components of the
// graph "squared float distance < tolerance^2", i.e. exactly the clusters, in exactly the order,
// that pcl::EuclideanClusterExtraction (min size 1, no max) returns with a kd-tree for the same
// points: each cluster's indices ascending, clusters in order of their lowest index, then
// PCL's own std::sort by size over the reversed list (largest first; its tie order is that
// sort's, reproduced by making the same call). Points are binned into XY columns of `cell`
// (the voxel size). Voxel centres (the detector's case: every point within 1e-3 voxels of a
// centre, a z span of at most 64 voxels, and the tolerance clear of every lattice distance) take
// the lattice path: the float test then says "|o|^2 <= m" for the integer voxel offset o, so a
// column is a 64-bit mask of z levels cut into connected segments, and segments of neighbouring
// columns join when one dilated by the z reach left at that offset meets the other (a union-find
// over segments, a few per column). Any other points take the point path: each column sorted by
// z, pairs of columns compared in one merge pass with the exact test, the column offsets searched
// widened by how far points lie from their column centres. Buffers are kept between calls.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

namespace peral::mapping {

class EuclideanClusters {
 public:
  /// `tolerance` [m]: clustering distance (PCL's setClusterTolerance, rounded to float as PCL
  /// does); `cell` [m]: XY column size, best the voxel size of the points.
  EuclideanClusters(double tolerance, double cell);
  /// Clusters `pts` (non-finite points are clusters of their own). Returns the cluster count.
  std::size_t extract(const std::vector<Eigen::Vector3f>& pts);
  std::size_t size() const { return spans_.size(); }
  /// Indices into the points of cluster i (i < size()), ascending.
  std::span<const int> operator[](std::size_t i) const {
    return {members_.data() + spans_[i].begin, spans_[i].size};
  }
  /// Did the last extract() take the voxel-lattice path (all points voxel centres)?
  bool lattice() const { return lattice_; }

 private:
  struct Span {
    std::uint32_t begin{0};
    std::uint32_t size{0};
  };
  int find(int i);
  void join(int a, int b);
  void join_columns(const std::vector<Eigen::Vector3f>& pts, std::uint32_t a, std::uint32_t b,
                    bool same);
  int column_at(std::int64_t x, std::int64_t y) const;
  std::int64_t column_x(std::size_t c) const;
  std::int64_t column_y(std::size_t c) const;
  bool lattice_test(double dev, std::int64_t z_levels);
  void join_points(const std::vector<Eigen::Vector3f>& pts, std::size_t columns, double dev);
  void join_lattice(std::size_t columns, std::int64_t z0);

  float r2_;  ///< squared tolerance as PCL's search compares it (float)
  double r_, cell_;
  static constexpr std::int64_t kMaxDenseColumns = 1 << 22;  ///< 16 MB of column starts at most
  /// [cells] points at most this far from voxel centres take the lattice path
  static constexpr double kLatticeDev = 1e-3;
  bool lattice_{false};
  std::int64_t reach2_{0};  ///< lattice: largest |o|^2 [voxels^2] closer than the tolerance

  std::vector<int> parent_, members_, label_, root_;
  std::vector<Span> spans_;
  // Columns: points of column c are order_[start_[c] .. start_[c + 1]), sorted by z. Dense grid
  // over the points' XY box (c = (y - y0) * nx + (x - x0)) when it is small enough, else a map.
  std::vector<std::uint32_t> start_, order_, fill_, col_of_;
  std::vector<std::int64_t> cx_, cy_, cz_;
  std::vector<std::uint32_t> seg_first_;  ///< lattice: column c's first segment (~0u: none)
  std::vector<std::uint32_t> seg_col_;  ///< lattice: a segment's column (a column's are contiguous)
  std::vector<std::uint64_t> seg_mask_;  ///< lattice: a segment's z levels (bit = level - z0)
  std::int64_t x0_{0}, y0_{0}, nx_{0}, ny_{0};
  bool dense_{true};
  std::unordered_map<std::int64_t, std::uint32_t> sparse_;  ///< column key -> column (not dense)
  std::vector<std::int64_t> keys_;                          ///< column keys (not dense)
};

}  // namespace peral::mapping
