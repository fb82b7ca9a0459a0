#include "peral/odometry/deskew.hpp"

#include <algorithm>

#include "peral/odometry/so3.hpp"

namespace peral::odom {

void deskew(const LidarFrame& frame, const std::vector<TrajSample>& traj, const NavState& end,
            const Eigen::Vector3d& lidar_in_body, std::vector<Eigen::Vector3f>& out) {
  out.resize(frame.points.size());
  if (traj.empty()) {
    for (std::size_t i = 0; i < frame.points.size(); ++i)
      out[i] = (frame.points[i].p.cast<double>() + lidar_in_body).cast<float>();
    return;
  }
  const Eigen::Matrix3d Rt_end = end.R.transpose();
  // Per IMU interval, points share the interval's inputs; cache the last interval's lookup.
  std::size_t k_cached = traj.size();
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const auto& pt = frame.points[i];
    const double t = frame.stamp + pt.t;
    std::size_t k = 0;
    if (k_cached < traj.size() && traj[k_cached].t <= t && (k_cached + 1 == traj.size() || t < traj[k_cached + 1].t)) {
      k = k_cached;
    } else {
      auto it = std::upper_bound(traj.begin(), traj.end(), t, [](double v, const TrajSample& s) { return v < s.t; });
      k = it == traj.begin() ? 0 : static_cast<std::size_t>(it - traj.begin()) - 1;
      k_cached = k;
    }
    const TrajSample& s = traj[k];
    const double tau = t - s.t;
    // Within one IMU interval the rotation angle is tiny: a second-order series is exact enough.
    const Eigen::Matrix3d S = skew(s.omega * tau);
    const Eigen::Matrix3d R = s.R * (Eigen::Matrix3d::Identity() + S + 0.5 * S * S);
    const Eigen::Vector3d p = s.p + s.v * tau + 0.5 * s.acc_w * tau * tau;
    const Eigen::Vector3d pw = R * (pt.p.cast<double>() + lidar_in_body) + p;
    out[i] = (Rt_end * (pw - end.p)).cast<float>();
  }
}

}  // namespace peral::odom
