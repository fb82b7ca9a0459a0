#include "peral/controller/pure_pursuit.hpp"

#include <algorithm>
#include <cmath>

namespace peral::controller {

void PurePursuit::set_path(const std::vector<Pose2>& path) {
  path_.clear();
  for (const auto& p : path)
    if (all_finite(p.x, p.y) && std::abs(p.x) < 1e5 && std::abs(p.y) < 1e5) path_.push_back(p);
  progress_ = 0;
}

PursuitResult PurePursuit::step(const Pose2& robot) {
  PursuitResult r;
  if (path_.empty() || !all_finite(robot.x, robot.y, robot.yaw)) return r;
  auto dist = [&robot](const Pose2& p) { return std::hypot(p.x - robot.x, p.y - robot.y); };
  // Progress only moves forward, searched in a window so a looping path is not short-cut.
  const std::size_t end = std::min(path_.size(), progress_ + 400);
  std::size_t best = progress_;
  for (std::size_t i = progress_; i < end; ++i)
    if (dist(path_[i]) < dist(path_[best])) best = i;
  progress_ = best;
  r.cross_error = dist(path_[best]);
  const double d_goal = dist(path_.back());
  if (d_goal < cfg_.goal_tolerance) {
    r.reached = true;
    return r;
  }
  std::size_t k = best;
  while (k + 1 < path_.size() && dist(path_[k]) < cfg_.lookahead) ++k;
  const Pose2& t = path_[k];
  const double c = std::cos(robot.yaw), s = std::sin(robot.yaw);
  const double lx = c * (t.x - robot.x) + s * (t.y - robot.y);
  const double ly = -s * (t.x - robot.x) + c * (t.y - robot.y);
  const double l2 = std::max(1e-6, lx * lx + ly * ly);
  const double alpha = std::atan2(ly, lx);
  if (std::abs(alpha) > cfg_.rotate_angle) {
    r.cmd = {0.0, std::copysign(0.6 * cfg_.max_w, alpha)};
    return r;
  }
  double v = std::max(cfg_.min_speed,
                      cfg_.speed * std::min(1.0, d_goal / std::max(1e-6, cfg_.slow_radius)));
  r.curvature = 2.0 * ly / l2;
  double w = v * r.curvature;
  if (std::abs(w) > cfg_.max_w) {  // keep the curvature, slow down instead
    v *= cfg_.max_w / std::abs(w);
    w = std::copysign(cfg_.max_w, w);
  }
  r.cmd = {v, w};
  return r;
}

}  // namespace peral::controller
