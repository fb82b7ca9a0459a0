#pragma once
// Encoder model of an actively rotating LiDAR mount: the sensor spins about a fixed axis of the
// mount at a constant rate, angle(t) = rate * t (t = stamp time [s]). Each point is rotated
// from the spinning sensor frame into the fixed mount frame with R(axis, rate * (stamp + t_i)),
// so downstream the LiDAR looks rigidly attached to the (base-mounted) IMU. The spin axis passes
// through the sensor origin (ranges, hence the blind zone, are unchanged).
#include <array>
#include <cstddef>
#include <vector>

#include "peral/lidar_ingest/cloud_filter.hpp"

namespace peral::lidar_ingest {

struct MountConfig {
  std::array<double, 3> axis{0.0, 0.0,
                             0.0};  ///< spin axis in the mount frame; zero = no rotating mount
  double rate{0.0};                 ///< [rad/s] spin rate (angle = rate * time)
};

class MountDerotator {
 public:
  explicit MountDerotator(MountConfig cfg = {});
  bool enabled() const { return enabled_; }
  /// Rotates `pts` in place into the mount frame; `stamp` = frame stamp [s]. Points whose t is
  /// not finite are left untouched (the filter drops them as bad_time). Returns points rotated.
  std::size_t apply(double stamp, std::vector<RawPoint>& pts) const;
  /// Mount angle [rad] at absolute time `t` [s], reduced to [0, 2 pi).
  double angle(double t) const;

 private:
  std::array<double, 3> u_{1.0, 0.0, 0.0};  ///< unit axis
  double rate_{0.0};
  bool enabled_{false};
};

}  // namespace peral::lidar_ingest
