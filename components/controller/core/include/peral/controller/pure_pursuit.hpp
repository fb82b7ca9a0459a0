#pragma once
// Pure pursuit along a planned path (goal mode): steer towards the path point one lookahead ahead,
// slow down near the goal, turn in place when the path is behind.
#include <cstddef>
#include <vector>

#include "peral/controller/types.hpp"

namespace peral::controller {

struct PurePursuitConfig {
  double lookahead{0.35};       ///< [m]
  double speed{0.4};            ///< cruise speed [m/s]
  double min_speed{0.06};       ///< speed floor while approaching [m/s]
  double slow_radius{0.5};      ///< start slowing down this far from the goal [m]
  double goal_tolerance{0.12};  ///< [m]
  double rotate_angle{1.2};     ///< turn in place when the target bearing exceeds this [rad]
  double max_w{2.0};            ///< [rad/s]
};

struct PursuitResult {
  Twist2 cmd;
  bool reached{false};
  double curvature{0.0};    ///< commanded curvature [1/m]
  double cross_error{0.0};  ///< distance to the path [m]
};

class PurePursuit {
 public:
  explicit PurePursuit(PurePursuitConfig cfg = {}) : cfg_(cfg) {}
  /// Path as (x, y) points; non-finite points are dropped. Resets progress.
  void set_path(const std::vector<Pose2>& path);
  bool has_path() const { return !path_.empty(); }
  PursuitResult step(const Pose2& robot);

 private:
  PurePursuitConfig cfg_;
  std::vector<Pose2> path_;
  std::size_t progress_{0};
};

}  // namespace peral::controller
