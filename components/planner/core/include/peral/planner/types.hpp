#pragma once
// Planar types of the planner core.
namespace peral::planner {

struct Point2 {
  double x{0.0};  ///< [m]
  double y{0.0};  ///< [m]
};

/// One sample of x*(t) (the fields of peral::msg::ReferenceSample).
struct TrajSample {
  double t{0.0};    ///< since start [s]
  double x{0.0};    ///< [m]
  double y{0.0};    ///< [m]
  double yaw{0.0};  ///< [rad]
  double v{0.0};    ///< [m/s]
  double w{0.0};    ///< [rad/s]
};

}  // namespace peral::planner
