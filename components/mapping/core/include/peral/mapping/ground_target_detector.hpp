#pragma once
// Finds human-sized targets lying on the ground in a set of occupied voxel centres:
//  1. ground: per XY cell the lowest voxel; cells are grown from the floor into neighbours
//     whose lowest voxel differs by at most a slope step (floors, ramps), cells under
//     objects get the height of a plane fitted to the ground cells around them;
//  2. voxels in a height band above that local ground;
//  3. Euclidean clustering (PCL);
//  4. keep clusters whose extent (PCA in XY), height, fill and clearance match a lying person.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace peral::mapping {

struct DetectorConfig {
  double voxel{0.05};              ///< [m] voxel size of the input centres
  double cell{0.2};                ///< [m] ground grid cell
  double floor_height{0.0};        ///< [m] seeds: cells whose lowest voxel is within seed_tolerance of this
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
  double length_min{1.2}, length_max{2.0};  ///< [m] long axis
  double width_min{0.3}, width_max{0.8};    ///< [m] short axis
  /// [m] top above local ground. 0.4, not 0.5: two adjacent 0.4 m crates in the lab world
  /// form a 1.3 x 0.7 m cluster; a lying person (the sim dummy: 0.22 m) is far lower.
  double height_min{0.1}, height_max{0.4};
  double min_fill{0.2};            ///< occupied XY voxel columns / (length*width) footprint
};

struct Detection {
  Eigen::Vector3d position;  ///< centroid of the cluster voxels [m]
  Eigen::Vector3d extent;    ///< length, width, height [m]
  double yaw{0.0};           ///< long-axis heading [rad]
  std::size_t voxels{0};
  double fill{0.0};
};

struct DetectorResult {
  std::vector<Detection> detections;
  std::size_t input_voxels{0};
  std::size_t ground_cells{0};
  std::size_t band_voxels{0};
  std::size_t clusters{0};
  // Rejection counts per reason (why candidates were not targets).
  std::size_t rejected_size{0}, rejected_extent{0}, rejected_height{0}, rejected_fill{0}, rejected_tall{0};
};

class GroundTargetDetector {
 public:
  explicit GroundTargetDetector(const DetectorConfig& cfg = {}) : cfg_(cfg) {}
  DetectorResult detect(const std::vector<Eigen::Vector3f>& occupied) const;
  const DetectorConfig& config() const { return cfg_; }

 private:
  DetectorConfig cfg_;
};

}  // namespace peral::mapping
