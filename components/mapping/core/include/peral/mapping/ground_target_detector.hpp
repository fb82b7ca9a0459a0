#pragma once
// Finds people lying on the ground in a set of occupied voxel centres:
//  1. ground: per XY cell the lowest voxel; cells are grown from the floor into neighbours
//     whose lowest voxel differs by at most a slope step (floors, ramps), cells under
//     objects get the height of a plane fitted to the ground cells around them;
//  2. voxels in a height band above that local ground;
//  3. Euclidean clustering (PCL);
//  4. a cluster too large or too high for a person is split at height discontinuities: its
//     columns higher than a level are peeled off (a box, a crate, a platform edge beside the
//     body) and the rest is split into connected pieces, level by level down to `peel_min`;
//  5. keep clusters whose extent (PCA in XY), height, fill and clearance match a lying person
//     and whose shape carries body evidence (body_shape.hpp: profile, narrow end, non-flat
//     top, nothing under it). Model and sources: components/mapping/DETECTOR.md.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "peral/mapping/body_shape.hpp"
#include "peral/mapping/return_heights.hpp"
#include "peral/mapping/voxel_query.hpp"

namespace peral::mapping {

struct DetectorConfig {
  double voxel{0.05};  ///< [m] voxel size of the input centres
  double cell{0.2};    ///< [m] ground grid cell
  double floor_height{
      0.0};  ///< [m] seeds: cells whose lowest voxel is within seed_tolerance of this
  double seed_tolerance{0.15};     ///< [m]
  double max_slope_deg{25.0};      ///< [deg] steepest ground grown into (the ramp is 14 deg)
  double step_tolerance{0.04};     ///< [m] added to the slope step between neighbouring cells
  double fit_radius{1.2};          ///< [m] ground cells used for the plane under non-ground cells
  double band_min{0.08};           ///< [m] above local ground (skip floor voxels and noise)
  double band_max{0.6};            ///< [m] above local ground
  double clearance_max{1.8};       ///< [m] voxels between band_max and this mark a cell "tall"
  double max_tall_fraction{0.25};  ///< clusters with more of their cells tall are furniture
  double cluster_tolerance{0.11};  ///< [m] Euclidean clustering distance
  int min_cluster_voxels{30};
  /// [m] long axis: stature of the 5th-percentile woman (~1.52 m) to the 95th-percentile man
  /// (~1.87 m, ANSUR II), widened for children and feet; see DETECTOR.md.
  double length_min{1.2}, length_max{2.0};
  double width_min{0.3}, width_max{0.8};  ///< [m] short axis (bideltoid breadth to elbow span)
  /// [m] top above local ground. 0.4, not 0.5: two adjacent 0.4 m crates in the lab world
  /// form a 1.3 x 0.7 m cluster; a lying person (the sim dummy: 0.22 m) is far lower.
  double height_min{0.1}, height_max{0.4};
  double min_fill{0.2};  ///< occupied XY voxel columns / (length*width) footprint
  /// Length and width span the voxels between this quantile and 1 - this along each axis (mixed
  /// returns at edges leave a sparse fringe of voxels beyond an object).
  double trim_fraction{0.03};
  double peel_min{
      0.3};  ///< [m] lowest level columns are peeled at when splitting (chest depth ~0.25 m)
  bool shape_test{true};  ///< false: the box test alone (steps 1-4, for comparison)
  BodyShapeConfig shape;  ///< body evidence (voxel is copied from `voxel`)
};

struct Detection {
  Eigen::Vector3d position;  ///< centroid of the cluster voxels [m]
  Eigen::Vector3d extent;    ///< length, width, height [m]
  double yaw{0.0};           ///< long-axis heading [rad]
  std::size_t voxels{0};
  double fill{0.0};
  bool split{false};                   ///< found after peeling a touching object off
  BodyShape shape;                     ///< the body evidence it passed with
  std::vector<Eigen::Vector3f> cells;  ///< its voxel centres [m] (what the tracker checks later)
};

struct DetectorResult {
  std::vector<Detection> detections;
  std::size_t input_voxels{0};
  std::size_t ground_cells{0};
  std::size_t band_voxels{0};
  std::size_t clusters{0};
  std::size_t split_clusters{0};  ///< clusters that were split (step 4)
  // Rejection counts per reason (why candidates were not targets).
  std::size_t rejected_size{0}, rejected_extent{0}, rejected_height{0}, rejected_fill{0},
      rejected_tall{0};
  std::size_t rejected_shape{0}, rejected_under{0};  ///< too few body cues / free space under it
};

class GroundTargetDetector {
 public:
  explicit GroundTargetDetector(const DetectorConfig& cfg = {});
  /// `query` (optional) answers free space for the "nothing under it" veto and the observed
  /// widths; `heights` (optional) gives the surface heights inside voxels for the height cues
  /// (without it: voxel centres, which a flat top near a voxel boundary fools).
  DetectorResult detect(const std::vector<Eigen::Vector3f>& occupied, const VoxelQuery& query = {},
                        const ReturnHeights* heights = nullptr) const;
  const DetectorConfig& config() const { return cfg_; }

 private:
  DetectorConfig cfg_;
};

}  // namespace peral::mapping
