#include "peral/planner/goal_navigator.hpp"

#include <cmath>

namespace peral::planner {

bool GoalNavigator::set_goal(Point2 g) {
  if (!std::isfinite(g.x) || !std::isfinite(g.y)) return false;
  goal_ = g;
  has_goal_ = true;
  reached_ = failed_for_map_ = false;
  path_.clear();
  need_plan_ = true;
  return true;
}

void GoalNavigator::set_costmap(Costmap map) {
  costmap_ = std::move(map);
  map_changed_ = true;
}

GoalStep GoalNavigator::step(double now) {
  GoalStep s;
  auto report = [&](GoalState st, std::string text) {
    s.state = last_state_ = st;
    s.text = last_text_ = std::move(text);
    return s;
  };
  if (!has_goal_) return report(GoalState::Idle, "no goal");
  if (reached_) return report(GoalState::Reached, "goal reached");
  if (!has_pose_) return report(GoalState::Planning, "waiting for odom");
  if (std::hypot(pose_.x - goal_.x, pose_.y - goal_.y) < cfg_.goal_tolerance) {
    reached_ = true;
    path_.clear();
    s.publish_path = true;
    return report(GoalState::Reached, "goal reached");
  }
  if (costmap_.empty()) return report(GoalState::Planning, "waiting for map/octomap");

  // Replan when there is no path (or a new goal), when a new map blocks the path ahead, or
  // periodically on map changes; after a failure, only a new map can change the answer.
  std::size_t progress = 0;
  double best = 1e18;
  for (std::size_t k = 0; k < path_.size(); ++k) {
    const double d = std::hypot(path_[k].x - pose_.x, path_[k].y - pose_.y);
    if (d < best) best = d, progress = k;
  }
  const bool blocked =
      map_changed_ && !path_.empty() && AStarPlanner::blocked(costmap_, path_, progress);
  const bool periodic = map_changed_ && now - last_plan_ >= cfg_.replan_period;
  const bool retry = failed_for_map_ ? map_changed_ : (path_.empty() || need_plan_);
  map_changed_ = false;
  if (!(blocked || periodic || retry)) {
    s.state = last_state_, s.text = last_text_;
    return s;
  }
  need_plan_ = false;
  last_plan_ = now;
  s.plan = AStarPlanner::plan(costmap_, pose_, goal_);
  s.planned = true;
  ++plans_;
  s.publish_path = true;
  if (s.plan.status == PlanStatus::Ok) {
    failed_for_map_ = false;
    path_ = s.plan.path;
    s.path = path_;
    return report(GoalState::Following, s.plan.text + (blocked ? " (replanned: blocked)" : ""));
  }
  failed_for_map_ = true;
  path_.clear();
  s.failed = true;
  const bool outside =
      s.plan.status == PlanStatus::GoalOutside || s.plan.status == PlanStatus::StartOutside;
  return report(outside ? GoalState::OutsideMap : GoalState::Unreachable, s.plan.text);
}

}  // namespace peral::planner
