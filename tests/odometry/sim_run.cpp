#include "sim_run.hpp"

#include <algorithm>

namespace peral::odometry::test {

TruthSample SimRun::truth_at(double t) const {
  if (truth.empty()) return {};
  if (t <= truth.front().t) return truth.front();
  if (t >= truth.back().t) return truth.back();
  auto it = std::lower_bound(truth.begin(), truth.end(), t,
                             [](const TruthSample& s, double v) { return s.t < v; });
  const TruthSample& b = *it;
  const TruthSample& a = *(it - 1);
  const double u = (t - a.t) / std::max(1e-12, b.t - a.t);
  TruthSample s;
  s.t = t;
  s.lidar.translation() = (1 - u) * a.lidar.translation() + u * b.lidar.translation();
  s.lidar.linear() = Eigen::Quaterniond(a.lidar.rotation())
                         .slerp(u, Eigen::Quaterniond(b.lidar.rotation()))
                         .toRotationMatrix();
  s.robot.translation() = (1 - u) * a.robot.translation() + u * b.robot.translation();
  s.robot.linear() = Eigen::Quaterniond(a.robot.rotation())
                         .slerp(u, Eigen::Quaterniond(b.robot.rotation()))
                         .toRotationMatrix();
  return s;
}

}  // namespace peral::odometry::test
