#pragma once
// Map completeness C = |V_ref ∩ V_est| / |V_ref| over occupied voxels at one evaluation
// resolution, overall and for the near-ground band (floor .. floor + near_ground_max).
#include <string>

#include "peral/mapping/voxel_set.hpp"

namespace peral::mapping {

struct CompletenessConfig {
  double floor_height{0.0};     ///< [m] world z of the floor
  double near_ground_max{0.3};  ///< [m] band top above the floor
};

struct CompletenessResult {
  bool ok{false};
  std::string error;                  ///< why not ok (e.g. resolution mismatch)
  double resolution{0.0};             ///< [m] evaluation resolution
  std::size_t reference_voxels{0};
  std::size_t estimate_voxels{0};
  std::size_t matched_voxels{0};
  std::size_t reference_near_ground{0};
  std::size_t matched_near_ground{0};
  double completeness{-1.0};              ///< [0..1], -1 when no reference voxels
  double completeness_near_ground{-1.0};  ///< [0..1], -1 when the band is empty
};

class CompletenessEvaluator {
 public:
  CompletenessEvaluator(VoxelSet reference, CompletenessConfig cfg = {});
  double resolution() const { return ref_.resolution(); }
  const VoxelSet& reference() const { return ref_; }
  /// `estimate` must be at the reference resolution (else an error result).
  CompletenessResult evaluate(const VoxelSet& estimate) const;
  /// Convenience: key the tree's occupied leaves at the reference resolution first.
  CompletenessResult evaluate(const octomap::OcTree& tree) const;

 private:
  VoxelSet ref_;
  VoxelSet ref_near_;
  CompletenessConfig cfg_;
};

}  // namespace peral::mapping
