#pragma once
// What the odometry knows about itself: one health state with a reason, per frame and on demand.
namespace peral::odometry {

/// Ordered by severity. Ok and Degenerate publish a usable pose (Degenerate: with a covariance
/// inflated along the weak directions); every other state publishes the pose as invalid.
enum class Health : int {
  Initialising = 0,  ///< waiting for a stationary IMU interval
  Ok,
  Degenerate,      ///< geometry constrains some pose directions weakly; the IMU carries them
  Coasting,        ///< no LiDAR update for more than max_coast (IMU only)
  Reinitialising,  ///< after an outage, clock jump or divergence: re-registering against the kept
                   ///< map
  ImuOutage,       ///< no IMU for more than imu_outage: frames tracked LiDAR-only, map frozen
  ClockJump,       ///< sensor stamps jumped against the receive clock: waiting for the new timeline
  Diverged,        ///< non-finite or physically impossible state: reset to the last good pose
};
const char* to_string(Health h);
/// The published pose may be used (Ok, Degenerate).
inline bool pose_valid(Health h) {
  return h == Health::Ok || h == Health::Degenerate;
}

}  // namespace peral::odometry
