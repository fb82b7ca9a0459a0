#pragma once
// OctoMap occupancy map fed by world-frame clouds. The fast path de-duplicates endpoints into
// voxel keys, carves free space along a budget of rays per frame (carve_rays, an evenly spaced
// subset whose phase rotates every frame, so successive frames carve different rays) bounded by
// carve_range and stopped short of the surface, de-duplicates the free keys, and updates each
// distinct voxel once, lazily (inner nodes refreshed by finish()). `plain` mode calls
// OcTree::insertPointCloud (every ray, every voxel) for comparison.
#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace peral::mapping {

struct MapperConfig {
  double resolution{0.05};       ///< [m] leaf size
  double max_range{12.0};        ///< [m] farther returns are not occupied; their rays are carved to here
  double min_range{0.15};        ///< [m] closer returns (robot shell) are dropped
  int carve_rays{200};           ///< free-space rays per frame (0 = one per point)
  double carve_range{4.0};       ///< [m] free space is carved this far at most (<= max_range)
  double carve_end_margin{0.1};  ///< [m] stop carving this short of the endpoint (keeps grazing floors)
  bool carve{true};              ///< free-space carving on/off
  double prob_hit{0.7};
  double prob_miss{0.4};
  double clamp_min{0.12};
  double clamp_max{0.97};
  bool plain{false};  ///< use OcTree::insertPointCloud (reference implementation, slow)
};

struct InsertResult {
  bool inserted{false};
  std::size_t points{0};       ///< points in the frame
  std::size_t non_finite{0};   ///< NaN / inf points skipped
  std::size_t too_close{0};    ///< < min_range
  std::size_t out_of_range{0}; ///< > max_range (carved only)
  std::size_t occupied_updates{0};
  std::size_t free_updates{0};
  std::size_t rays{0};
  std::size_t clamped_skips{0};  ///< voxel updates skipped: leaf already clamped that way
};

struct LeafCounts {
  std::size_t occupied{0};
  std::size_t free{0};
};

class OccupancyMapper {
 public:
  explicit OccupancyMapper(const MapperConfig& cfg = {});

  /// Insert one frame of world-frame points seen from `origin` (LiDAR position). Never throws.
  InsertResult insert(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin);
  /// Refresh inner nodes and prune (call before serializing or iterating inner nodes).
  void finish();

  const octomap::OcTree& tree() const { return tree_; }
  octomap::OcTree& tree() { return tree_; }
  const MapperConfig& config() const { return cfg_; }
  std::size_t frames() const { return frames_; }
  std::size_t memory_bytes() const { return tree_.memoryUsage(); }
  LeafCounts count_leaves() const;
  /// Occupied leaf centres (pruned leaves expanded), optionally inside an axis-aligned box.
  std::vector<Eigen::Vector3f> occupied_centres() const;
  std::vector<Eigen::Vector3f> occupied_centres(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) const;

 private:
  InsertResult insert_plain(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin);

  MapperConfig cfg_;
  octomap::OcTree tree_;
  std::size_t frames_{0};
  bool dirty_{false};
  // Scratch buffers reused across frames (no per-frame allocation once warm).
  std::vector<std::uint64_t> occ_, free_;
  std::vector<std::uint32_t> valid_;
  octomap::KeyRay ray_;
};

}  // namespace peral::mapping
