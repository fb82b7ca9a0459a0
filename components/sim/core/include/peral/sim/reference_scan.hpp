#pragma once
// Reference map = what the paper's terrestrial laser scan is: dense spherical scans from the
// world's tripod stations, voxelized at the evaluation resolution (OctoMap keys), written as
// PCD (one centroid per occupied voxel) and as an OctoMap .bt.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "peral/sim/world.hpp"

namespace peral::sim {

struct ReferenceScanConfig {
  double resolution{0.05};       ///< [m] voxel size (= map evaluation resolution)
  double angular_step_deg{0.0};  ///< [deg] scanner step; <= 0: resolution / 2 at 10 m
  double elev_min_deg{-60.0};    ///< [deg] the tripod hides the rest
  double elev_max_deg{90.0};     ///< [deg]
  double max_range{80.0};        ///< [m]
  double range_noise{0.002};     ///< [m] 1-sigma
};

struct ReferenceScanResult {
  std::vector<Eigen::Vector3f> voxel_points;  ///< centroid of the hits in each occupied voxel
  std::size_t rays{0};
  std::size_t hits{0};
  std::size_t stations{0};
  double resolution{0};
};

/// Throws std::runtime_error when the world lists no stations.
ReferenceScanResult make_reference_scan(const World& world, const ReferenceScanConfig& cfg, std::uint64_t seed);
/// Binary PCD (FIELDS x y z, float32). False with `why` on I/O errors.
bool write_pcd(const std::string& path, const std::vector<Eigen::Vector3f>& pts, std::string* why);
/// OctoMap binary tree with every point's voxel marked occupied.
bool write_octomap_bt(const std::string& path, const std::vector<Eigen::Vector3f>& pts, double resolution,
                      std::string* why);

}  // namespace peral::sim
