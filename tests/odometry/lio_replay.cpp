#include "lio_replay.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "peral/odometry/so3.hpp"

namespace peral::odometry::test {

ReplayScore replay(const SimRun& rec, LioConfig cfg, const Eigen::Vector3d& pivot_in_lidar,
                   const std::function<void(const FrameResult&)>& on_frame) {
  cfg.initial_lidar_pose = rec.initial_lidar;
  LidarInertialOdometry lio(cfg);
  ReplayScore sc;
  double se = 0, sa = 0;
  int n = 0;
  std::size_t i = 0;
  for (const auto& f : rec.frames) {
    float t_max = 0;
    for (const auto& p : f.points) t_max = std::max(t_max, p.t);
    const double t_end = f.stamp + t_max;
    while (i < rec.imu.size() && rec.imu[i].t <= t_end + 0.006) lio.add_imu(rec.imu[i++]);
    const FrameResult r = lio.add_frame(f);
    ++sc.frames;
    if (on_frame) on_frame(r);
    if (r.status != FrameResult::Status::Ok) continue;
    ++sc.frames_ok;
    const TruthSample truth = rec.truth_at(r.state.t);
    const Eigen::Isometry3d L = lio.lidar_pose(r.state);
    const Eigen::Vector3d pivot = L * pivot_in_lidar;
    const double e = (pivot - truth.pivot()).norm();
    se += e * e;
    sa +=
        std::pow(so3_log(truth.lidar.rotation().transpose() * L.rotation()).norm() * 180 / M_PI, 2);
    ++n;
    if (std::getenv("ODOM_DEBUG") && e > 0.03)
      std::printf(
          "  t=%.2f err %.3f m, inliers %d/%d iters %d, est %.3f %.3f %.3f true %.3f %.3f %.3f\n",
          r.state.t, e, r.inliers, r.points_used, r.iterations, pivot.x(), pivot.y(), pivot.z(),
          truth.pivot().x(), truth.pivot().y(), truth.pivot().z());
    sc.ate_max = std::max(sc.ate_max, e);
    sc.end_error = e;
  }
  for (std::size_t k = 1; k < rec.truth.size(); ++k)
    sc.distance += (rec.truth[k].pivot() - rec.truth[k - 1].pivot()).norm();
  sc.ate_rmse = n ? std::sqrt(se / n) : 1e9;
  sc.att_rmse_deg = n ? std::sqrt(sa / n) : 1e9;
  return sc;
}

}  // namespace peral::odometry::test
