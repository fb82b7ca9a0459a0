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
  /// Indices of the kept points of `pts` (in input order). resolution <= 0 keeps all; else a
  /// point without a voxel (VoxelMap::voxel_coords: not finite, or too far) is dropped and
  /// counted in refused().
  void apply(const std::vector<Eigen::Vector3f>& pts, std::vector<std::uint32_t>& keep);
  double resolution() const { return res_; }
  std::size_t refused() const { return refused_; }  ///< points dropped since construction

 private:
  double res_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> stamp_;  ///< generation per slot: slot is free when != gen_
  std::uint32_t gen_{0};
  std::size_t refused_{0};
};

}  // namespace peral::odometry
