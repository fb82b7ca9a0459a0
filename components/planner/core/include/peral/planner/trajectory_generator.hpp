#pragma once
// Time-parametrised reference trajectories x*(t) for the tracking experiments.
// Shapes are laid out in a local frame whose origin is the start point and whose +x is the start
// heading, then placed at `origin` / `heading`:
//   figure8: two tangent circles of diameter `figure8_diameter` (1 m -> 1 x 2 m footprint); start
//   at the tangent
//            point, first circle to the left (counter-clockwise), second clockwise;
//   circle:  radius `circle_radius`, counter-clockwise, centre to the left of the start;
//   oval:    ellipse `oval_length` x `oval_width` (4 x 2 m), start at the middle of a long side;
//   file:    a CSV polyline (x,y per line, world frame, used as is), smoothed by Catmull-Rom.
// Speed profile: raised-cosine ramps up and down (peak acceleration `accel`), constant `speed`
// in between; yaw is the path tangent, w = v * curvature.
#include <string>
#include <vector>

#include "peral/planner/types.hpp"

namespace peral::planner {

struct TrajectoryConfig {
  std::string shape{"figure8"};  ///< figure8 | circle | oval | file
  double speed{0.5};             ///< cruise speed [m/s]
  double accel{0.25};            ///< peak acceleration of the start/stop ramps [m/s^2]
  int laps{1};                   ///< closed shapes: number of laps
  double origin_x{0.0};          ///< start point [m]
  double origin_y{0.0};          ///< [m]
  double heading{0.0};           ///< start heading [rad]
  double figure8_diameter{1.0};  ///< diameter of each figure-8 circle [m]
  double circle_radius{1.0};     ///< [m]
  double oval_length{4.0};       ///< [m]
  double oval_width{2.0};        ///< [m]
  double sample_dt{0.02};        ///< sample spacing [s]
  std::string file;              ///< CSV path for shape = file
};

struct TrajectoryResult {
  bool ok{false};
  std::string error;  ///< why not ok (names the field / file / line)
  std::vector<TrajSample> samples;
  double length{0.0};    ///< path length [m]
  double duration{0.0};  ///< [s]
};

class TrajectoryGenerator {
 public:
  static TrajectoryResult generate(const TrajectoryConfig& cfg);
  /// Reads "x,y" lines (header line and '#' comments allowed).
  static bool load_csv(const std::string& path, std::vector<Point2>& out, std::string* error);
};

}  // namespace peral::planner
