#include "peral/odometry/scan_registration.hpp"

#include <cmath>

#include "peral/odometry/so3.hpp"

namespace peral::odometry {

RegistrationResult ScanRegistration::align(const VoxelMap& map,
                                           const std::vector<Eigen::Vector3f>& source,
                                           const Eigen::Isometry3d& initial) const {
  RegistrationResult res;
  Eigen::Matrix3d R = initial.rotation();
  Eigen::Vector3d p = initial.translation();
  PointToPlane p2p(cfg_.plane);
  for (int it = 0; it < cfg_.max_iterations; ++it) {
    res.iterations = it + 1;
    const PlaneSystem sys = p2p.build(map, source, R, p);
    res.inliers = sys.inliers;
    res.rmse = sys.inliers > 0 ? std::sqrt(sys.sum_r2 / sys.inliers) : 0.0;
    if (sys.inliers < 6) break;
    // Small damping keeps degenerate directions (a corridor) from exploding.
    const Eigen::Matrix<double, 6, 6> A = sys.HtH + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 1> dx = A.ldlt().solve(-sys.Htz);
    p += dx.head<3>();
    R = R * so3_exp(dx.tail<3>());
    if (dx.head<3>().norm() < cfg_.converged_step && dx.tail<3>().norm() < cfg_.converged_step) {
      res.converged = true;
      break;
    }
  }
  res.pose.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  res.pose.translation() = p;
  return res;
}

}  // namespace peral::odometry
