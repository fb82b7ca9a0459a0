#pragma once
// Voxel-grid downsampling keeping the first point per voxel. Reuses its hash table between
// frames, so the per-frame path allocates nothing once warmed up.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace peral::odometry {

class VoxelDownsample {
 public:
  explicit VoxelDownsample(double resolution = 0.4) : res_(resolution) {}
  /// Indices of the kept points of `pts` (in input order). resolution <= 0 keeps every finite
  /// point; else a point without a voxel (VoxelMap::voxel_coords: not finite, or too far) is
  /// dropped. Dropped points are counted in refused().
  void apply(const std::vector<Eigen::Vector3f>& pts, std::vector<std::uint32_t>& keep);
  double resolution() const { return res_; }
  std::size_t refused() const { return refused_; }  ///< points dropped since construction

 private:
  struct Slot {
    std::uint64_t key;
    std::uint32_t gen;  ///< the slot is free when != gen_
  };
  void grow();  ///< doubles the table, keeping this frame's voxels
  std::size_t slot_of(std::uint64_t key) const;

  double res_;
  std::vector<Slot> table_;  ///< sized by the voxels of a frame (load <= 0.5), not its points
  std::size_t used_{0};      ///< voxels of this frame in table_
  std::vector<std::uint64_t> keys_;  ///< voxel key per point of the frame (~0: none)
  int shift_{64 - 10};               ///< 64 - log2(table size)
  std::uint32_t gen_{0};
  std::size_t refused_{0};
};

}  // namespace peral::odometry
