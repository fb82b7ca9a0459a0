#pragma once
// A set of occupied voxels at one resolution, keyed exactly like octomap::OcTreeKey
// (floor(coord / res) + 2^15 per axis), stored as a sorted vector of packed 48-bit keys:
// building, intersecting and band-filtering 1M voxels stays in the tens of milliseconds.
#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace peral::mapping {

class VoxelSet {
 public:
  VoxelSet() = default;
  explicit VoxelSet(double resolution) : res_(resolution) {}

  /// Key the points at `resolution`; points outside the OcTreeKey range are counted in `dropped`.
  static VoxelSet from_points(const std::vector<Eigen::Vector3f>& pts, double resolution,
                              std::size_t* dropped = nullptr);
  /// Occupied leaves of `tree`, re-keyed at `resolution` (>= tree resolution; pruned leaves are
  /// expanded). Returns false with `why` when `resolution` is finer than the tree's.
  static bool from_octree(const octomap::OcTree& tree, double resolution, VoxelSet& out,
                          std::string* why);
  /// Same set at a coarser resolution (voxel centres re-keyed).
  VoxelSet rekeyed(double resolution) const;

  double resolution() const { return res_; }
  std::size_t size() const { return keys_.size(); }
  bool empty() const { return keys_.empty(); }
  bool contains(std::uint64_t key) const;
  /// Number of keys present in both sets (same resolution required; caller checks).
  std::size_t intersection_size(const VoxelSet& other) const;
  /// Voxels whose centre z lies in [z_min, z_max].
  VoxelSet band(double z_min, double z_max) const;
  Eigen::Vector3d centre(std::uint64_t key) const;
  std::vector<Eigen::Vector3f> centres() const;
  const std::vector<std::uint64_t>& keys() const { return keys_; }

  static std::uint64_t pack(const octomap::OcTreeKey& k) {
    return (std::uint64_t{k[0]} << 32) | (std::uint64_t{k[1]} << 16) | std::uint64_t{k[2]};
  }
  static octomap::OcTreeKey unpack(std::uint64_t p) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(p >> 32),
                              static_cast<octomap::key_type>(p >> 16),
                              static_cast<octomap::key_type>(p));
  }
  /// OcTreeKey of coordinate c at resolution res; false when out of range or not finite.
  static bool key_of(double res, double x, double y, double z, std::uint64_t& key);
  /// Adopt unsorted keys (sorted and de-duplicated here).
  void assign(std::vector<std::uint64_t> keys);

 private:
  double res_{0.05};
  std::vector<std::uint64_t> keys_;  ///< sorted, unique
};

}  // namespace peral::mapping
