#include "peral/odometry/deskew.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::odometry {
namespace {

// A deskewed coordinate beyond this is no LiDAR return [m] (the MID360 reaches 70 m). Such a
// point (a hostile ~3e38 m one, finite as a float) overflowed the double -> float conversion,
// which is undefined behaviour; it becomes NaN instead, which the downsampler and the map refuse
// and count (points_refused in the odometry diagnostics).
constexpr double kMaxCoordinate = 1e6;

Eigen::Vector3f to_float_or_nan(const Eigen::Vector3d& v) {
  if (!(v.cwiseAbs().maxCoeff() <= kMaxCoordinate))  // NaN fails the comparison too
    return Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  return v.cast<float>();
}

}  // namespace

void deskew(const LidarFrame& frame, const std::vector<TrajSample>& traj, const NavState& end,
            const Eigen::Isometry3d& lidar_in_body, std::vector<Eigen::Vector3f>& out) {
  out.resize(frame.points.size());
  if (traj.empty()) {
    for (std::size_t i = 0; i < frame.points.size(); ++i)
      out[i] = to_float_or_nan(lidar_in_body * frame.points[i].p.cast<double>());
    return;
  }
  // Per IMU interval k, a point at tau after its start lands in the end frame at
  //   Rt_end (R_k Exp(w tau) p + p_k + v tau + a tau^2 / 2 - p_end)
  // = M_k q(tau) + o_k + u_k tau + h_k tau^2,  q = p + th x p + th x (th x p) / 2, th = w tau.
  // M, o, u, h are per interval, so a point costs two cross products and one 3x3 product.
  const Eigen::Matrix3d Rt_end = end.R.transpose();
  const Eigen::Matrix3d R_bl = lidar_in_body.linear();
  const Eigen::Vector3d t_bl = lidar_in_body.translation();
  std::size_t k_cached = traj.size();
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  Eigen::Vector3d o = Eigen::Vector3d::Zero(), u = o, h = o, w = o;
  double t_k = 0;
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const auto& pt = frame.points[i];
    const double t = frame.stamp + pt.t;
    const bool in_cached = k_cached < traj.size() && traj[k_cached].t <= t &&
                           (k_cached + 1 == traj.size() || t < traj[k_cached + 1].t);
    if (!in_cached) {
      auto it = std::upper_bound(traj.begin(), traj.end(), t,
                                 [](double v, const TrajSample& s) { return v < s.t; });
      const std::size_t k =
          it == traj.begin() ? 0 : static_cast<std::size_t>(it - traj.begin()) - 1;
      if (k != k_cached) {
        const TrajSample& s = traj[k];
        M = Rt_end * s.R;
        o = Rt_end * (s.p - end.p);
        u = Rt_end * s.v;
        h = 0.5 * (Rt_end * s.acc_w);
        w = s.omega;
        t_k = s.t;
        k_cached = k;
      }
    }
    const double tau = t - t_k;
    const Eigen::Vector3d p = R_bl * pt.p.cast<double>() + t_bl;  // body frame at the point's time
    const Eigen::Vector3d th = w * tau;
    const Eigen::Vector3d txp = th.cross(p);
    const Eigen::Vector3d q = p + txp + 0.5 * th.cross(txp);
    out[i] = to_float_or_nan(M * q + o + (u + h * tau) * tau);
  }
}

}  // namespace peral::odometry
