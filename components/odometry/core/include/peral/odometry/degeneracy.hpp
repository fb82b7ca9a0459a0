#pragma once
// Degeneracy of a point-to-plane registration: eigen-analysis of its 6x6 information matrix and
// the projection that keeps the update out of the weakly constrained directions (solution
// remapping, Zhang et al., ICRA 2016), so that the prior (the IMU) alone carries them.
//
// Scale: rotation is expressed as the displacement it causes at the RMS range L of the matched
// points (theta * L), and the information is divided by w * n (per-residual weight times matches).
// A direction's normalised eigenvalue is then the mean squared alignment of the residual
// Jacobians with it: 1/3 for an evenly constrained box room, ~0 along a featureless corridor.
#include <Eigen/Core>
#include <string>

namespace peral::odometry {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

struct DegeneracyConfig {
  double min_eigenvalue{0.01};  ///< normalised eigenvalue below which a direction counts as weak
};

struct DegeneracyResult {
  int weak{0};                     ///< number of weak directions
  Vec6 eigenvalues{Vec6::Zero()};  ///< normalised, ascending
  Mat6 directions{
      Mat6::Identity()};        ///< columns: eigenvectors in scaled [dp, L*dtheta] coordinates
  Mat6 keep{Mat6::Identity()};  ///< projection onto the well-constrained subspace, in [dp, dtheta]
  double scale{1};              ///< [m] L
  /// e.g. "translation along (1.00, 0.02, 0.00) [eig 0.0004]; yaw [eig 0.0010]"
  std::string describe() const;
};

class Degeneracy {
 public:
  explicit Degeneracy(DegeneracyConfig cfg = {}) : cfg_(cfg) {}
  /// H = sum J J^T over `n` matches (unweighted), `mean_range2` [m^2] mean squared point range.
  DegeneracyResult analyse(const Mat6& H, int n, double mean_range2) const;
  const DegeneracyConfig& config() const { return cfg_; }

 private:
  DegeneracyConfig cfg_;
};

}  // namespace peral::odometry
