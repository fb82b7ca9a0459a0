#pragma once
// A* on the costmap (8-connected, octile heuristic, step cost = length * (1 + cell cost)), then
// line-of-sight shortcutting and resampling. Blocked cells are never entered, except that a start
// inside the inflation band may move outwards (distance to obstacles non-decreasing).
#include <cstddef>
#include <string>
#include <vector>

#include "peral/planner/costmap.hpp"

namespace peral::planner {

enum class PlanStatus { Ok, StartOutside, GoalOutside, GoalBlocked, StartBlocked, Unreachable };
const char* to_string(PlanStatus s);

struct AStarConfig {
  bool shortcut{true};   ///< line-of-sight smoothing
  double spacing{0.05};  ///< output waypoint spacing [m]
  std::size_t max_expansions{4000000};
};

struct PlanResult {
  PlanStatus status{PlanStatus::Unreachable};
  std::vector<Point2> path;  ///< start .. goal
  double length{0.0};        ///< [m]
  std::size_t expanded{0};
  std::string text;  ///< human-readable status
};

class AStarPlanner {
 public:
  static PlanResult plan(const Costmap& map, Point2 start, Point2 goal,
                         const AStarConfig& cfg = {});
  /// True if any waypoint of `path` from index `from` on is blocked in `map` (replanning trigger).
  static bool blocked(const Costmap& map, const std::vector<Point2>& path, std::size_t from = 0);
};

}  // namespace peral::planner
