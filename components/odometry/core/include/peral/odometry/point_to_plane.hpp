#pragma once
// Point-to-plane residuals against the voxel map: k nearest neighbours, a plane fitted by PCA,
// planes rejected when the neighbours are not flat, the residual gated by range.
#include <vector>

#include "peral/odometry/voxel_map.hpp"
#include "peral/odometry/types.hpp"

namespace peral::odometry {

struct PointToPlaneConfig {
  int knn{5};                 ///< neighbours per plane
  double max_nn_dist{1.0};    ///< [m] farthest neighbour accepted
  double max_plane_dev{0.1};  ///< [m] reject the plane if any neighbour is farther from it
  double max_flatness{0.1};   ///< reject unless smallest/middle covariance eigenvalue is below this
  double gate{0.1};  ///< [m/sqrt(m)] accept |r| < gate*sqrt(range) (farther points err more)
  double max_residual{0.5};  ///< [m] hard cap on |r|
};

/// Gauss-Newton normal equations of the 6-dof pose part [dp, dtheta] (right perturbation).
struct PlaneSystem {
  Eigen::Matrix<double, 6, 6> HtH{Eigen::Matrix<double, 6, 6>::Zero()};
  Eigen::Matrix<double, 6, 1> Htz{Eigen::Matrix<double, 6, 1>::Zero()};
  double sum_r2{0};
  double sum_range2{0};  ///< [m^2] sum of squared ranges of the inliers (degeneracy scale)
  int inliers{0};
  int no_plane{0};  ///< too few neighbours or not flat
  int gated{0};     ///< plane found, residual too large
};

class PointToPlane {
 public:
  explicit PointToPlane(PointToPlaneConfig cfg = {}) : cfg_(cfg) {}
  /// Body-frame points `pts`, pose (R, p): build the system. When `planes` is non-null and
  /// `reuse` is true, the planes stored there are reused instead of searching the map again.
  struct Plane {
    Eigen::Vector3f n{Eigen::Vector3f::Zero()};
    float d{0};
    bool valid{false};
  };
  PlaneSystem build(const VoxelMap& map, const std::vector<Eigen::Vector3f>& pts,
                    const Eigen::Matrix3d& R, const Eigen::Vector3d& p,
                    std::vector<Plane>* planes = nullptr, bool reuse = false) const;
  const PointToPlaneConfig& config() const { return cfg_; }

 private:
  bool fit(const VoxelMap::Knn& nn, Plane& out) const;
  PointToPlaneConfig cfg_;
};

}  // namespace peral::odometry
