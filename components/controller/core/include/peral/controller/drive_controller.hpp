#pragma once
// The 100 Hz drive pipeline: safety -> mode (manual | trajectory | goal) -> nominal (v, w) ->
// oscillation shaping -> wheel speeds with saturation and acceleration limits.
// Times are host seconds; the component feeds messages in and calls step() from its timer.
#include <cstdint>
#include <string>
#include <vector>

#include "peral/controller/diff_drive.hpp"
#include "peral/controller/oscillation_shaper.hpp"
#include "peral/controller/pure_pursuit.hpp"
#include "peral/controller/reference_track.hpp"
#include "peral/controller/safety_monitor.hpp"
#include "peral/controller/tracking_controller.hpp"

namespace peral::controller {

enum class DriveMode : std::uint8_t {
  Stop = 0,
  Trajectory = 1,
  Goal = 2,
  Manual = 3
};  // = WheelCommand MODE_*

struct DriveConfig {
  DriveMode mode{DriveMode::Trajectory};  ///< trajectory or goal (manual overrides either)
  double max_v{0.6};                      ///< [m/s]
  double max_w{3.0};                      ///< [rad/s]
  double manual_timeout{0.5};             ///< cmd/manual older than this is ignored [s]
  bool manual_ignores_odometry{false};    ///< allow manual driving with stale odometry
  bool extrapolate_pose{
      true};  ///< predict the pose from the odom stamp to now with the last command
  DiffDriveConfig drive;
  TrackingConfig tracking;
  PurePursuitConfig pursuit;
  ExcitationConfig excitation;
  SafetyConfig safety;
};

struct DriveOutput {
  WheelSpeeds wheels;
  DriveMode mode{DriveMode::Stop};
  StopReason stop{StopReason::None};
  Twist2 nominal;           ///< before excitation
  Twist2 command;           ///< after excitation, before wheel limits
  TrackingResult tracking;  ///< trajectory mode errors
  RefSample ref;            ///< reference in effect
  ExcitationOutput excitation;
  bool finished{false};  ///< trajectory done / goal reached
  bool active{false};    ///< following a reference or a plan right now
};

struct DriveCounters {
  std::uint64_t steps{0}, stops{0}, rejected_odom{0}, rejected_manual{0}, rejected_reference{0},
      saturated{0};
};

class DriveController {
 public:
  DriveController(DriveConfig cfg, std::uint64_t seed);

  /// Reference samples with the host time [s] of t = 0. Returns false (and keeps the old one) if
  /// invalid.
  bool set_reference(std::vector<RefSample> samples, double start_time, std::string* why = nullptr);
  void set_plan(const std::vector<Pose2>& path);
  /// Odometry received at host time `t_rx` with stamp `t_stamp`. Rejects non-finite / huge values.
  bool odometry(double t_rx, double t_stamp, const Pose2& pose, double position_var);
  bool manual(double t_rx, const Twist2& cmd);
  void set_coverage(double c) { coverage_ = c; }
  /// Measured LiDAR pitch (> 0 nose down) [rad] and pitch rate [rad/s], `age` [s] old.
  void attitude(double pitch, double pitch_rate, double age) {
    shaper_.observe_pitch(pitch, pitch_rate, age);
  }
  SafetyMonitor& safety() { return safety_; }

  DriveOutput step(double now);
  const DriveCounters& counters() const { return counters_; }
  const DriveConfig& config() const { return cfg_; }
  const OscillationShaper& shaper() const { return shaper_; }

 private:
  Pose2 current_pose(double now) const;
  DriveOutput stop_output(StopReason r, DriveMode shown);

  DriveConfig cfg_;
  DiffDrive drive_;
  TrackingController tracker_;
  PurePursuit pursuit_;
  OscillationShaper shaper_;
  SafetyMonitor safety_;
  ReferenceTrack track_;
  double ref_start_{0.0};
  Pose2 pose_;
  double pose_stamp_{0.0};
  bool has_pose_{false};
  Twist2 manual_cmd_;
  double manual_t_{-1e18};
  double coverage_{-1.0};
  double last_step_{0.0};
  bool has_step_{false};
  Twist2 last_cmd_;
  WheelSpeeds last_wheels_;
  DriveCounters counters_;
};

}  // namespace peral::controller
