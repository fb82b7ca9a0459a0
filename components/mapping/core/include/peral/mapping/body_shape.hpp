#pragma once
// Shape evidence that a low, elongated object is a person lying on the floor rather than a
// bench, a rolled carpet or a cushion. The model and the sources of its numbers are in
// components/mapping/DETECTOR.md. Input: the object's voxel columns (one per XY voxel), with
// the top and bottom of its occupied voxels above the local ground. Cues:
//  A. height profile along the body axis: torso and head stand higher than the legs;
//  B. a narrow end: the head is far narrower than the shoulders -- measured only where the map
//     observed where the object ends across its axis (free space beside both edges): a side
//     seen from one side only (the far side occluded) has no measured width;
//  C. a top that is not one flat level (a box, a bench, a mattress are);
//  veto: observed free space under the object (a seat on legs, a shelf board).
// A body needs at least `min_cues` of A, B, C and no veto.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "peral/mapping/voxel_query.hpp"

namespace peral::mapping {

struct Column {
  Eigen::Vector2d xy;  ///< column centre [m]
  float ground{0};     ///< local ground height [m]
  float top{0};        ///< highest occupied voxel centre above the ground [m]
  float bottom{0};     ///< lowest occupied voxel centre above the ground [m]
  /// Surface height at the column's top above the ground [m], from the returns inside the top
  /// voxel (ReturnHeights); NaN: not known, `top` stands for it. Cues A and C read this.
  float surface{std::numeric_limits<float>::quiet_NaN()};
  float height() const { return std::isnan(surface) ? top : surface; }
};

struct BodyShapeConfig {
  double voxel{0.05};      ///< [m] map resolution
  double slice{0.1};       ///< [m] slice length along the axis for the profiles
  double end_length{0.1};  ///< [m] end segment compared with the widest slice (half a head length)
  double contrast_min{0.15};        ///< A profile: (p90 - p10) / p90 of slice heights at least this
  double end_width_ratio_max{0.7};  ///< B narrow end: end width / widest slice at most this
  /// B uses only widths whose both lateral edges are bounded by observed free space (false: every
  /// slice, as if the whole cross-section were always seen; for comparison).
  bool observed_widths{true};
  int edge_search{3};        ///< [voxels] how far beyond an edge column free space is looked for
  double flat_top_max{0.6};  ///< C at most this share of columns at the top level
  int min_cues{2};           ///< of A, B, C
  double raised_min{0.1};    ///< [m] veto: a column whose lowest voxel is this high is raised...
  double under_free_max{
      0.3};  ///< ...and with free space under it; more than this share of columns = furniture
};

struct BodyShape {
  double contrast{0.0};            ///< height-profile contrast along the axis
  double profile_step{0.0};        ///< [m] p90 - p10 of the slice heights
  double end_width_ratio{1.0};     ///< narrowest observed end / widest observed slice (1: none)
  std::size_t slices{0};           ///< non-empty slices along the axis
  std::size_t observed_slices{0};  ///< of those, both lateral edges bounded by free space
  bool end_observed{false};        ///< some end segment has both edges bounded (B measurable)
  double flat_top{1.0};            ///< share of columns at the top level
  double under_free{0.0};          ///< share of columns raised above observed free space
  unsigned cues{0};                ///< bit 0: A profile contrast, 1: B narrow end, 2: C not flat
  bool veto{false};                ///< free space under it
  bool body{false};
  int cue_count() const { return int(cues & 1u) + int((cues >> 1) & 1u) + int((cues >> 2) & 1u); }
};

/// `axis`: unit long axis in XY; `query` (may be empty) answers the free-space veto.
BodyShape measure_body_shape(const std::vector<Column>& columns, const Eigen::Vector2d& axis,
                             const BodyShapeConfig& cfg, const VoxelQuery& query);

}  // namespace peral::mapping
