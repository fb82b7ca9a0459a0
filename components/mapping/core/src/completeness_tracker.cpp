#include "peral/mapping/completeness_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace peral::mapping {

namespace {
constexpr int kMaxVal = 32768;  // octomap tree_max_val for depth 16
}

CompletenessTracker::CompletenessTracker(VoxelSet reference, double map_resolution,
                                         CompletenessConfig cfg)
    : ref_(std::move(reference)), map_res_(map_resolution), cfg_(cfg) {
  same_res_ = std::abs(ref_.resolution() - map_res_) < 1e-9 * map_res_;
  if (ref_.resolution() < map_res_ * (1.0 - 1e-9))
    error_ = "evaluation resolution " + std::to_string(ref_.resolution()) +
             " m is finer than the map resolution " + std::to_string(map_res_) + " m";
  hits_.assign(ref_.size(), 0);
  near_.resize(ref_.size());
  // Same band predicate as CompletenessEvaluator (VoxelSet::band on voxel centres).
  const double z0 = cfg_.floor_height, z1 = cfg_.floor_height + cfg_.near_ground_max;
  for (std::size_t i = 0; i < ref_.size(); ++i) {
    const double z = ref_.centre(ref_.keys()[i]).z();
    near_[i] = z >= z0 && z <= z1;
    near_total_ += near_[i] ? 1 : 0;
  }
}

void CompletenessTracker::add(const octomap::OcTreeKey& k, int delta) {
  std::uint64_t key;
  if (same_res_) {
    key = VoxelSet::pack(k);
  } else {  // re-key the map voxel's centre, as VoxelSet::from_octree does
    const double c[3] = {(int(k[0]) - kMaxVal + 0.5) * map_res_,
                         (int(k[1]) - kMaxVal + 0.5) * map_res_,
                         (int(k[2]) - kMaxVal + 0.5) * map_res_};
    if (!VoxelSet::key_of(ref_.resolution(), c[0], c[1], c[2], key)) return;
  }
  const auto& keys = ref_.keys();
  const auto it = std::lower_bound(keys.begin(), keys.end(), key);
  if (it == keys.end() || *it != key) return;  // not in the reference: precision, not completeness
  const auto i = static_cast<std::size_t>(it - keys.begin());
  const bool was = hits_[i] > 0;
  hits_[i] = static_cast<std::uint16_t>(int(hits_[i]) + delta);
  const bool is = hits_[i] > 0;
  if (was == is) return;
  const int step = is ? 1 : -1;
  matched_ += step;
  if (near_[i]) matched_near_ += step;
}

void CompletenessTracker::apply(std::span<const VoxelChange> changes) {
  if (!error_.empty()) return;
  for (const auto& c : changes) {
    const bool was = c.from == VoxelState::Occupied, is = c.to == VoxelState::Occupied;
    if (was != is) add(c.key, is ? 1 : -1);
  }
}

void CompletenessTracker::rebuild(const octomap::OcTree& tree) {
  std::fill(hits_.begin(), hits_.end(), 0);
  matched_ = matched_near_ = 0;
  if (!error_.empty()) return;
  VoxelSet occ;
  VoxelSet::from_octree(tree, tree.getResolution(), occ, nullptr);
  for (auto k : occ.keys()) add(VoxelSet::unpack(k), 1);
}

CompletenessResult CompletenessTracker::result() const {
  CompletenessResult r;
  r.resolution = ref_.resolution();
  r.reference_voxels = ref_.size();
  r.reference_near_ground = near_total_;
  if (!error_.empty()) {
    r.error = error_;
    return r;
  }
  r.matched_voxels = matched_;
  r.matched_near_ground = matched_near_;
  if (r.reference_voxels > 0) r.completeness = double(matched_) / double(r.reference_voxels);
  if (near_total_ > 0) r.completeness_near_ground = double(matched_near_) / double(near_total_);
  r.ok = true;
  return r;
}

}  // namespace peral::mapping
