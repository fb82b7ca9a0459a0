#pragma once
// iVox-style local map: points bucketed in a hashed voxel grid, k-nearest-neighbour search over
// the voxel and its neighbours, bounded to a radius around the robot.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace peral::odometry {

struct VoxelMapConfig {
  double resolution{0.5};        ///< [m] voxel edge
  int max_points_per_voxel{20};  ///< points kept per voxel
  double min_point_dist{0.1};    ///< [m] a new point closer than this to a kept one is skipped
  double radius{40.0};           ///< [m] voxels farther than this from the robot are dropped
  int neighbourhood{7};          ///< voxels searched: 7 (faces), 19 (faces+edges) or 27
};

class VoxelMap {
 public:
  static constexpr int kMaxK = 8;
  struct Knn {
    std::array<Eigen::Vector3f, kMaxK> pts;
    std::array<float, kMaxK> d2;
    int n{0};
  };

  /// [voxels] Coordinates of a key: 2^20 - 1 voxels from the origin (524 km at 0.5 m).
  static constexpr int kKeyRange = (1 << 20) - 1;

  explicit VoxelMap(VoxelMapConfig cfg = {});
  /// Points without a key (see voxel_coords) are refused and counted in refused_points().
  void insert(const std::vector<Eigen::Vector3f>& world_points);
  /// Up to k (<= kMaxK) nearest map points within sqrt(max_d2) of q, sorted by distance (none
  /// when q has no key).
  void knn(const Eigen::Vector3f& q, int k, float max_d2, Knn& out) const;
  /// Drop voxels farther than `radius` from `centre`; returns how many.
  std::size_t prune(const Eigen::Vector3d& centre);
  void clear();

  std::size_t num_voxels() const { return voxels_.size(); }
  std::size_t num_points() const { return num_points_; }
  std::size_t memory_bytes() const;
  const VoxelMapConfig& config() const { return cfg_; }
  /// Points insert() refused since construction (clear() keeps the count).
  std::size_t refused_points() const { return refused_; }

  /// Grid coordinates of p in voxels of 1 / inv_res. False, c untouched, when p has none: a
  /// coordinate not finite or kKeyRange voxels or more from the origin. Its float -> int
  /// conversion would be undefined (a hostile 1e30 m point on lidar/points), and pack() would
  /// wrap its 21 bits per axis onto a voxel near the origin.
  static bool voxel_coords(const Eigen::Vector3f& p, float inv_res, std::array<int, 3>& c);
  /// 21 bits per axis: distinct for coordinates within kKeyRange + 1 voxels (a neighbour of any
  /// voxel_coords result).
  static std::uint64_t pack(int x, int y, int z);

 private:
  struct Voxel {
    std::uint64_t key;
    Eigen::Vector3f centre;
    std::vector<Eigen::Vector3f> pts;
  };
  bool key_of(const Eigen::Vector3f& p, std::uint64_t& key) const;  ///< false: no key
  int find(std::uint64_t key) const;                                ///< voxel index or -1
  void table_insert(std::uint64_t key, int idx);
  void rehash(std::size_t buckets);

  VoxelMapConfig cfg_;
  float inv_res_;
  std::vector<Voxel> voxels_;
  std::vector<std::uint64_t> tkeys_;  ///< open-addressing table: keys (kEmpty = free)
  std::vector<int> tvals_;            ///< voxel index per table slot
  std::vector<std::array<int, 3>> offsets_;
  std::size_t num_points_{0};
  std::size_t refused_{0};
};

}  // namespace peral::odometry
