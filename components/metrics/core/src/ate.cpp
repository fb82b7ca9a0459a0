#include "peral/metrics/ate.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace peral::metrics {
namespace {

// Rigid transform (no scale) that maps `src` onto `dst` in the least-squares sense.
Eigen::Isometry3d align_se3(const std::vector<Eigen::Vector3d>& src,
                            const std::vector<Eigen::Vector3d>& dst) {
  Eigen::Matrix3Xd a(3, src.size()), b(3, dst.size());
  for (std::size_t i = 0; i < src.size(); ++i) {
    a.col(static_cast<Eigen::Index>(i)) = src[i];
    b.col(static_cast<Eigen::Index>(i)) = dst[i];
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = Eigen::umeyama(a, b, false);
  return T;
}

}  // namespace

AteResult compute_ate(const Trajectory& estimate, const Trajectory& truth, AteAlign align) {
  AteResult r;
  // Step 1: pair each estimate with the truth interpolated at its stamp.
  std::vector<Eigen::Vector3d> est, gt;
  Trajectory gt_span;
  for (const auto& e : estimate) {
    Eigen::Vector3d p;
    if (!interpolate_position(truth, e.t, p)) continue;
    est.push_back(e.p);
    gt.push_back(p);
    gt_span.push_back({e.t, p, Eigen::Quaterniond::Identity()});
  }
  r.matched = est.size();
  if (est.empty()) return r;
  // Step 2: optionally remove the best rigid offset (needs 3 non-collinear points to be
  // meaningful).
  if (align == AteAlign::Se3 && est.size() >= 3) {
    const Eigen::Isometry3d T = align_se3(est, gt);
    for (auto& p : est) p = T * p;
  }
  // Step 3: statistics of the position residuals.
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double d = (est[i] - gt[i]).norm();
    sum += d;
    sum_sq += d * d;
    r.max = std::max(r.max, d);
  }
  const auto n = static_cast<double>(est.size());
  r.mean = sum / n;
  r.rmse = std::sqrt(sum_sq / n);
  r.final_error = (est.back() - gt.back()).norm();
  // Step 4: drift relative to the distance the truth travelled over the same span.
  r.path_length = path_length(gt_span);
  r.drift_pct = r.path_length > 1e-6 ? 100.0 * r.final_error / r.path_length : 0.0;
  return r;
}

}  // namespace peral::metrics
