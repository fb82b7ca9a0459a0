#pragma once
// Goal mode's decisions, apart from DDS: when to (re)plan, what state to report. The planner
// component feeds it the goal, the pose and each new costmap and publishes what a step returns.
#include <cstddef>
#include <string>
#include <vector>

#include "peral/planner/astar_planner.hpp"
#include "peral/planner/costmap.hpp"
#include "peral/planner/types.hpp"

namespace peral::planner {

struct GoalNavigatorConfig {
  double goal_tolerance{0.15};  ///< REACHED within this distance [m]
  double replan_period{
      3.0};  ///< replan at most this often on map changes (always when blocked) [s]
};

/// What the planner reports (values of peral_msgs PlannerStatus).
enum class GoalState { Idle, Planning, Following, Reached, Unreachable, OutsideMap };

struct GoalStep {
  GoalState state{GoalState::Idle};
  std::string text;
  bool planned{false};       ///< A* ran in this step (`plan` holds its result)
  bool publish_path{false};  ///< `path` changed: publish it (empty = cleared)
  bool failed{false};        ///< the plan just made failed (a warning)
  std::vector<Point2> path;  ///< valid when publish_path
  PlanResult plan;           ///< valid when planned
};

class GoalNavigator {
 public:
  explicit GoalNavigator(GoalNavigatorConfig cfg = {}) : cfg_(cfg) {}

  /// A new goal; false (and the previous goal kept) when it is not finite.
  bool set_goal(Point2 g);
  void set_pose(Point2 p) { pose_ = p, has_pose_ = true; }
  /// A costmap built from a new map: the next step may replan.
  void set_costmap(Costmap map);

  /// One planning-loop tick at time `now` [s].
  GoalStep step(double now);

  const Costmap& costmap() const { return costmap_; }
  std::size_t plans() const { return plans_; }
  bool has_goal() const { return has_goal_; }
  Point2 goal() const { return goal_; }

 private:
  GoalNavigatorConfig cfg_;
  Costmap costmap_;
  Point2 goal_, pose_;
  bool has_goal_{false}, has_pose_{false}, reached_{false};
  bool map_changed_{false}, failed_for_map_{false}, need_plan_{false};
  std::vector<Point2> path_;
  double last_plan_{0.0};  ///< [s]
  GoalState last_state_{GoalState::Idle};
  std::string last_text_;
  std::size_t plans_{0};
};

}  // namespace peral::planner
