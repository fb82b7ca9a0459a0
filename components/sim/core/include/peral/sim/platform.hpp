#pragma once
// The robot under test: one of the four platforms of the paper's comparison (PERAL sphere,
// mecanum base with a fixed or statically tilted LiDAR, quadruped with a rotating LiDAR), all
// driven by the same wheel commands and all carrying the same MID360. Owns the body dynamics and
// the LiDAR mount; the world is seen only through a ground query (height + slope) and an
// obstacle query. Defaults per kind: platform_specs.hpp (sources in PLATFORMS.md).
#include <Eigen/Geometry>
#include <functional>
#include <string>

#include "peral/sim/mecanum_base.hpp"
#include "peral/sim/quadruped_base.hpp"
#include "peral/sim/rng.hpp"
#include "peral/sim/sphere_dynamics.hpp"
#include "peral/sim/world.hpp"

namespace peral::sim {

/// Sphere: PERAL; Wheeled: mecanum base, horizontal LiDAR; StaticTilt: the same, LiDAR pitched
/// down; Rotating: quadruped with a rotating LiDAR mount.
enum class PlatformKind { Sphere, Wheeled, StaticTilt, Rotating };
/// "sphere" | "wheeled" | "static_tilt" | "rotating"; false when unknown.
bool parse_platform_kind(const std::string& s, PlatformKind& out);

struct PlatformConfig {
  PlatformKind kind{PlatformKind::Sphere};
  SphereConfig sphere;
  MecanumConfig mecanum;
  QuadrupedConfig quadruped;
  /// [m] LiDAR optical centre relative to the pivot (shell centre / base reference point),
  /// unit/base frame.
  Eigen::Vector3d lidar_offset{0.0, 0.0, 0.047};
  double base_height{0.125};  ///< [m] mecanum: pivot (reference point) above the floor (sphere:
                              ///< R_s; quadruped: body_height)
  double tilt_deg{10.0};      ///< static_tilt: LiDAR pitch, > 0 = nose down [deg]
  /// rotating: spin axis in the base frame, through the LiDAR origin. Mount angle at sim time t
  /// [s] (0 at start) is exactly rotate_rate * t, so an encoder model (lidar_ingest mount_axis /
  /// mount_rate) reproduces it from the frame stamps.
  Eigen::Vector3d rotate_axis{1.0, 0.0, 0.0};
  double rotate_rate{1.0};  ///< rotating: [rad/s]
  double vibration{0.003};  ///< mecanum: chassis vibration (roller passes) at 0.5 m/s [rad]
  /// Encoder counts per revolution of a drive/wheels-convention wheel, for the board's reports
  /// (sphere: its wheels' counts; mecanum: its wheels' scaled by r_c / r_m); 0 = exact speeds.
  double encoder_cpr{2248.86};
};

/// Ground under a point: height [m] and incline along `yaw` [rad] (uphill > 0).
struct GroundSample {
  double height{0};
  double slope{0};
};
using GroundQuery = std::function<GroundSample(double x, double y, double yaw)>;
/// Free distance [m] from the pivot along a horizontal direction (yaw) at pivot height.
using ClearanceQuery = std::function<double(const Eigen::Vector3d& from, double yaw)>;

struct PlatformState {
  Eigen::Isometry3d robot{Eigen::Isometry3d::Identity()};  ///< pivot, yaw-only frame, in world
  Eigen::Isometry3d lidar{Eigen::Isometry3d::Identity()};  ///< LiDAR frame in world
  /// IMU frame in world: the LiDAR's built-in IMU (= lidar), except on the rotating platform,
  /// whose IMU sits on the base at the LiDAR origin with the axes of the non-rotated LiDAR frame
  /// (a spinning IMU never looks stationary to the odometry's initialisation).
  Eigen::Isometry3d imu{Eigen::Isometry3d::Identity()};
  double mount_angle{0};  ///< [rad] rotating: rotate_rate * t; else 0
  double speed{0};        ///< [m/s] forward, horizontal
  double yaw_rate{0};     ///< [rad/s]
  double unit_pitch{0};   ///< [rad] LiDAR/unit pitch about the robot y axis, > 0 = nose down
  double unit_roll{0};    ///< [rad] about the robot x axis (right-handed)
  double wheel_left{0}, wheel_right{0};  ///< [rad/s]
  double motor_power{0};                 ///< [W]
  double distance{0};  ///< [m] shell rolling distance R_s*phi (sphere) / odometer (bases)
};

class Platform {
 public:
  Platform(PlatformConfig cfg, const Pose2D& start, Rng rng);
  void set_wheels(double left, double right);
  /// Advance by dt [s] at time t [s] (end of the step), querying the world for ground and
  /// obstacles.
  void step(double t, double dt, const GroundQuery& ground, const ClearanceQuery& clearance);
  /// Put the robot on the ground at its current x/y (call once before stepping).
  void place(const GroundQuery& ground);
  const PlatformState& state() const { return st_; }
  const PlatformConfig& config() const { return cfg_; }
  SphereDynamics& sphere() { return sphere_; }
  MecanumBase& mecanum() { return mecanum_; }
  QuadrupedBase& quadruped() { return quadruped_; }

 private:
  void update_state(double t, const GroundSample& g);
  PlatformConfig cfg_;
  SphereDynamics sphere_;
  MecanumBase mecanum_;
  QuadrupedBase quadruped_;
  Rng rng_;
  double vib_phase_[4]{};
  double ground_slope_{0};
  PlatformState st_;
};

}  // namespace peral::sim
