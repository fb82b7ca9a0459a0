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

  explicit VoxelMap(VoxelMapConfig cfg = {});
  void insert(const std::vector<Eigen::Vector3f>& world_points);
  /// Up to k (<= kMaxK) nearest map points within sqrt(max_d2) of q, sorted by distance.
  void knn(const Eigen::Vector3f& q, int k, float max_d2, Knn& out) const;
  /// Drop voxels farther than `radius` from `centre`; returns how many.
  std::size_t prune(const Eigen::Vector3d& centre);
  void clear();

  std::size_t num_voxels() const { return voxels_.size(); }
  std::size_t num_points() const { return num_points_; }
  std::size_t memory_bytes() const;
  const VoxelMapConfig& config() const { return cfg_; }

 private:
  struct Voxel {
    std::uint64_t key;
    Eigen::Vector3f centre;
    std::vector<Eigen::Vector3f> pts;
  };
  std::uint64_t key_of(const Eigen::Vector3f& p) const;
  static std::uint64_t pack(int x, int y, int z);
  int find(std::uint64_t key) const;  ///< voxel index or -1
  void table_insert(std::uint64_t key, int idx);
  void rehash(std::size_t buckets);

  VoxelMapConfig cfg_;
  float inv_res_;
  std::vector<Voxel> voxels_;
  std::vector<std::uint64_t> tkeys_;  ///< open-addressing table: keys (kEmpty = free)
  std::vector<int> tvals_;            ///< voxel index per table slot
  std::vector<std::array<int, 3>> offsets_;
  std::size_t num_points_{0};
};

}  // namespace peral::odometry
