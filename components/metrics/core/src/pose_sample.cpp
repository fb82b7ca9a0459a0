#include "peral/metrics/pose_sample.hpp"

#include <algorithm>

namespace peral::metrics {

bool interpolate_position(const Trajectory& traj, double t, Eigen::Vector3d& out) {
  if (traj.empty() || t < traj.front().t || t > traj.back().t) return false;
  auto hi = std::lower_bound(traj.begin(), traj.end(), t,
                             [](const PoseSample& s, double v) { return s.t < v; });
  if (hi == traj.begin()) {
    out = hi->p;
    return true;
  }
  auto lo = hi - 1;
  const double span = hi->t - lo->t;
  const double a = span > 0.0 ? (t - lo->t) / span : 0.0;
  out = (1.0 - a) * lo->p + a * hi->p;
  return true;
}

double path_length(const Trajectory& traj) {
  double len = 0.0;
  for (std::size_t i = 1; i < traj.size(); ++i) len += (traj[i].p - traj[i - 1].p).norm();
  return len;
}

}  // namespace peral::metrics
