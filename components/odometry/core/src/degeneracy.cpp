#include "peral/odometry/degeneracy.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

namespace peral::odometry {

DegeneracyResult Degeneracy::analyse(const Mat6& H, int n, double mean_range2) const {
  DegeneracyResult r;
  if (n <= 0) return r;
  r.scale = std::sqrt(std::max(mean_range2, 1.0));
  // Scaled coordinates y = S x, S = diag(1, 1, 1, L, L, L): Hs = S^-1 H S^-1 / n.
  Vec6 s_inv;
  s_inv << 1, 1, 1, 1 / r.scale, 1 / r.scale, 1 / r.scale;
  const Mat6 Hs = s_inv.asDiagonal() * H * s_inv.asDiagonal() / static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Mat6> es(Hs);
  r.eigenvalues = es.eigenvalues();
  r.directions = es.eigenvectors();
  Mat6 Pg = Mat6::Zero();  // projector onto the strong eigenvectors (scaled coordinates)
  for (int i = 0; i < 6; ++i) {
    if (r.eigenvalues(i) < cfg_.min_eigenvalue)
      ++r.weak;
    else
      Pg += r.directions.col(i) * r.directions.col(i).transpose();
  }
  // Back to [dp, dtheta]: x = S^-1 y, so the projector is S^-1 Pg S.
  Vec6 s;
  s << 1, 1, 1, r.scale, r.scale, r.scale;
  r.keep = s_inv.asDiagonal() * Pg * s.asDiagonal();
  return r;
}

std::string DegeneracyResult::describe() const {
  std::string out;
  char buf[160];
  for (int i = 0; i < weak; ++i) {
    const Vec6 d = directions.col(i);
    const bool rot = d.tail<3>().squaredNorm() > d.head<3>().squaredNorm();
    const Eigen::Vector3d a = (rot ? d.tail<3>() : d.head<3>()).normalized();
    std::snprintf(buf, sizeof buf, "%s%s about/along (%.2f, %.2f, %.2f) [eig %.4f]",
                  out.empty() ? "" : "; ", rot ? "rotation" : "translation", a.x(), a.y(), a.z(),
                  eigenvalues(i));
    out += buf;
  }
  return out;
}

}  // namespace peral::odometry
