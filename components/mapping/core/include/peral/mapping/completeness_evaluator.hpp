#pragma once
// Map completeness against a reference survey, two ways:
//  - evaluate(): the exact figure C = |V_ref ∩ V_est| / |V_ref| over occupied voxel keys at the
//    evaluation resolution (cheap; the mapping's completeness over time);
//  - score(): the robust figure the experiments report. A reference voxel counts as seen when an
//    estimated occupied voxel centre lies within `tolerance` of one of its survey points (recall at
//    a distance threshold, as 3-D reconstruction benchmarks score), so grid alignment does not
//    decide it: a perfect map shifted by 1 cm keeps >= 98 % (test), where the exact figure drops to
//    ~74 % on floors and walls that lie on voxel boundaries. Precision = share of estimated voxels
//    within `tolerance` of a survey point, so a map full of voxels cannot score. The near-ground
//    band is 0..near_ground_max above the *local* floor (a ramp's surface is ground), from the
//    height each survey point carries; recall per category from the points' labels.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "peral/mapping/voxel_set.hpp"

namespace peral::mapping {

/// Survey point labels, as `peral world reference` writes them (PCD field `label`).
enum class SurveyCategory : std::uint8_t {
  Floor = 0,
  Wall,
  Ceiling,
  Furniture,
  LowObject,
  Target,
  Unknown
};
inline constexpr int kSurveyCategories = 7;
const char* to_string(SurveyCategory c);

/// What a survey saw: points (centroids of fine voxels) with their label and height above the
/// local floor. A bare voxel set converts with heights z - floor_height and unknown labels.
struct SurveyReference {
  std::vector<Eigen::Vector3f> points;
  std::vector<SurveyCategory> category;  ///< one per point
  std::vector<float> height;             ///< [m] above the local floor, one per point
  static SurveyReference from_voxels(const VoxelSet& v, double floor_height);
};

struct CompletenessConfig {
  double floor_height{0.0};     ///< [m] world z of the floor (references without heights)
  double near_ground_max{0.3};  ///< [m] band top above the (local) floor
  double tolerance{-1.0};       ///< [m] score(): match distance; < 0 = the evaluation resolution
};

struct CompletenessResult {
  bool ok{false};
  std::string error;       ///< why not ok (e.g. resolution mismatch)
  double resolution{0.0};  ///< [m] evaluation resolution
  double tolerance{0.0};   ///< [m] score() only
  std::size_t reference_voxels{0};
  std::size_t estimate_voxels{0};
  std::size_t matched_voxels{0};
  std::size_t reference_near_ground{0};
  std::size_t matched_near_ground{0};
  double completeness{-1.0};              ///< [0..1], -1 when no reference voxels
  double completeness_near_ground{-1.0};  ///< [0..1], -1 when the band is empty
  // score() only:
  double completeness_exact{-1.0};  ///< exact key intersection (the paper's style)
  std::size_t precise_voxels{0};    ///< estimated voxels within tolerance of the survey
  double precision{-1.0};           ///< [0..1], -1 for an empty estimate
  std::array<std::size_t, kSurveyCategories> reference_by_category{}, matched_by_category{};
  /// Per reference voxel (order of reference().keys()): seen within tolerance.
  std::vector<bool> matched;
};

class CompletenessEvaluator {
 public:
  CompletenessEvaluator(VoxelSet reference, CompletenessConfig cfg = {});
  /// `resolution`: evaluation voxel size the survey points are grouped into.
  CompletenessEvaluator(SurveyReference survey, double resolution, CompletenessConfig cfg = {});
  double resolution() const { return ref_.resolution(); }
  const VoxelSet& reference() const { return ref_; }
  /// Per reference voxel: mean height of its points above the local floor [m], its category.
  const std::vector<float>& voxel_height() const { return voxel_height_; }
  const std::vector<SurveyCategory>& voxel_category() const { return voxel_category_; }
  /// Reference voxel `v` lies in the near-ground band of score() (height above its local floor).
  bool voxel_near_ground(std::size_t v) const {
    return voxel_height_[v] >= -resolution() && voxel_height_[v] <= cfg_.near_ground_max;
  }
  /// Exact intersection; `estimate` must be at the reference resolution (else an error result).
  CompletenessResult evaluate(const VoxelSet& estimate) const;
  /// Convenience: key the tree's occupied leaves at the reference resolution first.
  CompletenessResult evaluate(const octomap::OcTree& tree) const;
  /// Robust score; `estimate` at any resolution not coarser than the reference's (its voxel
  /// centres are matched by distance).
  CompletenessResult score(const VoxelSet& estimate) const;

 private:
  void build_voxels(double floor_height);
  VoxelSet ref_;
  VoxelSet ref_near_;
  CompletenessConfig cfg_;
  SurveyReference survey_;
  std::vector<std::uint32_t> point_voxel_;  ///< per survey point: index into ref_.keys()
  std::vector<float> voxel_height_;
  std::vector<SurveyCategory> voxel_category_;
};

}  // namespace peral::mapping
