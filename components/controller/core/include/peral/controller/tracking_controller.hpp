#pragma once
// Trajectory tracking: PID on the along-track, cross-track and heading errors (in the frame of
// the reference sample) plus feed-forward of the reference twist (v*, w*).
#include "peral/controller/pid.hpp"
#include "peral/controller/types.hpp"

namespace peral::controller {

struct TrackingConfig {
  // Along-track gains stay low: the speed loop sees the drive unit's ~1 Hz pitch resonance (the
  // shell speed swings with the unit), and kp 2 made that mode unstable in the simulator.
  PidGains along{1.0, 0.3, 0.0, 0.1, 0.03, 0.05};   ///< e_along [m] -> added v [m/s]
  PidGains cross{10.0, 3.0, 0.0, 0.3, 0.03, 0.05};  ///< e_cross [m] -> added w [rad/s]
  PidGains heading{3.5, 0.0, 0.0, 0.5, 0.03, 1e9};  ///< e_heading [rad] -> added w [rad/s]
  double cross_min_speed{0.05};  ///< [m/s] below this |v*| cross-track feedback is off
  double max_v{0.6};             ///< [m/s]
  double max_w{3.0};             ///< [rad/s]
};

struct TrackingResult {
  Twist2 cmd;             ///< nominal command, clamped to max_v / max_w
  double e_along{0.0};    ///< reference ahead of the robot > 0 [m]
  double e_cross{0.0};    ///< reference to the left of the robot > 0 [m]
  double e_heading{0.0};  ///< yaw* - yaw [rad]
  double error{0.0};      ///< position error norm [m]
  bool valid{false};      ///< false when inputs were non-finite (cmd is zero)
};

class TrackingController {
 public:
  explicit TrackingController(TrackingConfig cfg = {});
  TrackingResult step(const Pose2& robot, const RefSample& ref, double dt);
  void reset();

 private:
  TrackingConfig cfg_;
  Pid along_, cross_, heading_;
};

}  // namespace peral::controller
