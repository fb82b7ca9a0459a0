#pragma once
// iVox-style local map: points bucketed in a hashed voxel grid, k-nearest-neighbour search over
// the voxel and its neighbours, bounded to a radius around the robot.
#include <array>
#include <cmath>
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
  /// Hint: a knn(q) follows soon; loads what it will read, in dependent stages called for the
  /// same q some searches apart: 0 the table slots, 1 (slots in) the voxel records, 2 (records
  /// in) the first point blocks. No effect on results.
  void prefetch(const Eigen::Vector3f& q, int stage = 0) const;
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
  // Flat storage: a voxel's points live in fixed-size blocks of one shared array (one block
  // for the default cap of 20, chained beyond kBlock), so a search touches one table slot, one
  // 32-byte voxel record and contiguous coordinates (x, y, z arrays: four distances per SSE
  // instruction) instead of a heap vector per voxel.
  static constexpr int kBlock = 32;  ///< [points] most points per block
  struct Voxel {
    std::uint64_t key;
    Eigen::Vector3f centre;
    int n;      ///< points kept
    int first;  ///< first block (index into next_)
    int last;   ///< block the next point goes to
  };
  struct Slot {
    std::uint64_t key;  ///< kEmpty = free
    int voxel;          ///< index into voxels_
  };
  bool key_of(const Eigen::Vector3f& p, std::uint64_t& key) const;  ///< false: no key
  int find(std::uint64_t key) const;                                ///< voxel index or -1
  void table_insert(std::uint64_t key, int idx);
  void rehash(std::size_t buckets);
  int new_block();

  VoxelMapConfig cfg_;
  float inv_res_;
  int block_;  ///< points per block: min(max_points_per_voxel, kBlock) rounded up to 4
  std::vector<Voxel> voxels_;
  std::vector<Slot> table_;  ///< open addressing, linear probing, load <= 0.5
  std::vector<float> soa_;   ///< block b: x[block_], y[block_], z[block_] from b * 3 * block_
  std::vector<int> next_;    ///< next block of the same voxel (-1: none)
  std::vector<int> free_;    ///< blocks of pruned voxels, reused first
  std::vector<std::uint64_t> deltas_;  ///< key offset of each searched neighbour (pack is linear)
  std::vector<std::array<int, 3>> offsets_;
  std::size_t num_points_{0};
  std::size_t refused_{0};
};

// Inline: called per point by the downsampling, the map insert and every search.
inline std::uint64_t VoxelMap::pack(int x, int y, int z) {
  const auto u = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1FFFFF; };
  return (u(x) << 42) | (u(y) << 21) | u(z);
}

inline bool VoxelMap::voxel_coords(const Eigen::Vector3f& p, float inv_res, std::array<int, 3>& c) {
  constexpr float lim = static_cast<float>(kKeyRange);  // exact in a float (< 2^24)
  std::array<int, 3> v{};
  for (int a = 0; a < 3; ++a) {
    const float s = p[a] * inv_res;
    if (!(s > -lim && s < lim)) return false;  // NaN fails both comparisons
    v[static_cast<std::size_t>(a)] = static_cast<int>(std::floor(s));
  }
  c = v;
  return true;
}

}  // namespace peral::odometry
