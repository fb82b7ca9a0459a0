#pragma once
// Scan-to-map registration (Gauss-Newton, point-to-plane): the LiDAR-only half of the filter
// update, used for the real scan-pair check and as a stand-alone tool.
#include <Eigen/Geometry>
#include <vector>

#include "peral/odometry/point_to_plane.hpp"
#include "peral/odometry/voxel_map.hpp"

namespace peral::odometry {

struct ScanRegistrationConfig {
  PointToPlaneConfig plane{};
  int max_iterations{30};
  double converged_step{1e-4};  ///< [m or rad] stop when the update is smaller
};

struct RegistrationResult {
  Eigen::Isometry3d pose{Eigen::Isometry3d::Identity()};  ///< maps source points into the map frame
  bool converged{false};
  int iterations{0};
  int inliers{0};
  double rmse{0};  ///< [m] point-to-plane residual RMS over inliers
};

class ScanRegistration {
 public:
  explicit ScanRegistration(ScanRegistrationConfig cfg = {}) : cfg_(cfg) {}
  RegistrationResult align(const VoxelMap& map, const std::vector<Eigen::Vector3f>& source,
                           const Eigen::Isometry3d& initial) const;

 private:
  ScanRegistrationConfig cfg_;
};

}  // namespace peral::odometry
