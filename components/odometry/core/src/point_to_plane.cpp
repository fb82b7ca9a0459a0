#include "peral/odometry/point_to_plane.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace peral::odometry {

bool PointToPlane::fit(const VoxelMap::Knn& nn, Plane& out) const {
  out.valid = false;
  if (nn.n < std::max(3, cfg_.knn)) return false;
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (int i = 0; i < nn.n; ++i) c += nn.pts[i];
  c /= static_cast<float>(nn.n);
  Eigen::Matrix3f C = Eigen::Matrix3f::Zero();
  for (int i = 0; i < nn.n; ++i) {
    const Eigen::Vector3f d = nn.pts[i] - c;
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es;
  es.computeDirect(C);
  // Neighbours along a line (one scan ring on the ground) fit any plane through that line: the
  // normal is then arbitrary. Require a clearly 2-D spread: smallest eigenvalue well below the
  // middle one.
  const Eigen::Vector3f ev = es.eigenvalues();
  if (ev(0) > static_cast<float>(cfg_.max_flatness) * ev(1)) return false;
  const Eigen::Vector3f n = es.eigenvectors().col(0).normalized();  // smallest eigenvalue
  const float d = -n.dot(c);
  const float dev = static_cast<float>(cfg_.max_plane_dev);
  for (int i = 0; i < nn.n; ++i)
    if (std::abs(n.dot(nn.pts[i]) + d) > dev) return false;
  out = {n, d, true};
  return true;
}

PlaneSystem PointToPlane::build(const VoxelMap& map, const std::vector<Eigen::Vector3f>& pts,
                                const Eigen::Matrix3d& R, const Eigen::Vector3d& p,
                                std::vector<Plane>* planes, bool reuse) const {
  PlaneSystem sys;
  if (planes && !reuse) planes->assign(pts.size(), Plane{});
  const Eigen::Matrix3f Rf = R.cast<float>();
  const Eigen::Vector3f pf = p.cast<float>();
  const float max_d2 = static_cast<float>(cfg_.max_nn_dist * cfg_.max_nn_dist);
  VoxelMap::Knn nn;
  Plane local;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3f& pb = pts[i];
    const Eigen::Vector3f pw = Rf * pb + pf;
    Plane* pl = planes ? &(*planes)[i] : &local;
    if (!reuse || !planes) {
      // The map's table is cold (the mapping ran since the last frame): ask for the slots of
      // a search a few points ahead while this one runs.
      constexpr std::size_t kAhead = 12;
      if (i + kAhead < pts.size()) map.prefetch(Rf * pts[i + kAhead] + pf, 0);
      if (i + 8 < pts.size()) map.prefetch(Rf * pts[i + 8] + pf, 1);
      if (i + 4 < pts.size()) map.prefetch(Rf * pts[i + 4] + pf, 2);
      map.knn(pw, cfg_.knn, max_d2, nn);
      fit(nn, *pl);
    }
    if (!pl->valid) {
      ++sys.no_plane;
      continue;
    }
    const double r = static_cast<double>(pl->n.dot(pw) + pl->d);
    const double range = pb.cast<double>().norm();
    if (std::abs(r) > std::min(cfg_.max_residual, cfg_.gate * std::sqrt(std::max(range, 1.0)))) {
      ++sys.gated;
      continue;
    }
    // dr/d(dp) = n^T, dr/d(dtheta) = -n^T R [pb]x  =  (pb x (R^T n))^T
    const Eigen::Vector3d n = pl->n.cast<double>();
    Eigen::Matrix<double, 6, 1> J;
    J.head<3>() = n;
    J.tail<3>() = pb.cast<double>().cross(R.transpose() * n);
    sys.HtH.noalias() += J * J.transpose();
    sys.Htz += J * r;
    sys.sum_r2 += r * r;
    sys.sum_range2 += range * range;
    ++sys.inliers;
  }
  return sys;
}

}  // namespace peral::odometry
