#pragma once
// Holds LiDAR frames until the IMU has reached their last point, so deskewing and propagation
// never extrapolate the IMU; a frame the IMU does not cover within `max_wait` of its arrival is
// released anyway (the odometry then extrapolates and counts it). Only the newest `max_pending`
// frames are kept while the IMU stalls: a stale frame is worth less than a current one.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

#include "peral/odometry/types.hpp"

namespace peral::odometry {

struct FrameSyncConfig {
  double max_wait{0.05};       ///< [s] host time a frame may wait for the IMU to cover it
  std::size_t max_pending{3};  ///< frames held at most; the oldest is dropped beyond
};

class FrameSync {
 public:
  struct Ready {
    LidarFrame frame;
    std::int64_t arrived_ns;  ///< [ns] host clock at arrival
  };
  explicit FrameSync(FrameSyncConfig cfg = {}) : cfg_(cfg) {}
  /// Queues a frame that arrived at host time `arrived_ns`; true when the oldest frame was dropped.
  bool push(LidarFrame frame, std::int64_t arrived_ns);
  /// The oldest frame, when the IMU (newest sample stamped `last_imu_time` [s]) covers its last
  /// point, or when `timeout` and it has waited longer than max_wait at host time `now_ns`.
  std::optional<Ready> pop(double last_imu_time, std::int64_t now_ns, bool timeout);
  std::size_t size() const { return pending_.size(); }
  long dropped() const { return dropped_; }  ///< frames dropped because the queue was full

 private:
  struct Pending {
    double t_end;  ///< [s] stamp of the frame's last point
    Ready ready;
  };
  FrameSyncConfig cfg_;
  std::deque<Pending> pending_;
  long dropped_{0};
};

}  // namespace peral::odometry
