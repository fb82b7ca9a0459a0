#include "peral/mapping/completeness_evaluator.hpp"

#include <cmath>

namespace peral::mapping {

CompletenessEvaluator::CompletenessEvaluator(VoxelSet reference, CompletenessConfig cfg)
    : ref_(std::move(reference)), cfg_(cfg) {
  ref_near_ = ref_.band(cfg_.floor_height, cfg_.floor_height + cfg_.near_ground_max);
}

CompletenessResult CompletenessEvaluator::evaluate(const VoxelSet& est) const {
  CompletenessResult r;
  r.resolution = ref_.resolution();
  r.reference_voxels = ref_.size();
  r.reference_near_ground = ref_near_.size();
  r.estimate_voxels = est.size();
  if (std::abs(est.resolution() - ref_.resolution()) > 1e-9 * ref_.resolution()) {
    r.error = "estimate resolution " + std::to_string(est.resolution()) + " m differs from reference resolution " +
              std::to_string(ref_.resolution()) + " m";
    return r;
  }
  r.matched_voxels = ref_.intersection_size(est);
  r.matched_near_ground = ref_near_.intersection_size(est);
  if (r.reference_voxels > 0) r.completeness = double(r.matched_voxels) / double(r.reference_voxels);
  if (r.reference_near_ground > 0)
    r.completeness_near_ground = double(r.matched_near_ground) / double(r.reference_near_ground);
  r.ok = true;
  return r;
}

CompletenessResult CompletenessEvaluator::evaluate(const octomap::OcTree& tree) const {
  VoxelSet est;
  std::string why;
  if (!VoxelSet::from_octree(tree, ref_.resolution(), est, &why)) {
    CompletenessResult r;
    r.resolution = ref_.resolution();
    r.reference_voxels = ref_.size();
    r.error = why;
    return r;
  }
  return evaluate(est);
}

}  // namespace peral::mapping
