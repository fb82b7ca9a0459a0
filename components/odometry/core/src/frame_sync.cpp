#include "peral/odometry/frame_sync.hpp"

#include <algorithm>
#include <utility>

namespace peral::odometry {

bool FrameSync::push(LidarFrame frame, std::int64_t arrived_ns) {
  float t_max = 0;
  for (const auto& p : frame.points) t_max = std::max(t_max, p.t);
  const double t_end = frame.stamp + t_max;
  pending_.push_back({t_end, {std::move(frame), arrived_ns}});
  if (pending_.size() <= cfg_.max_pending) return false;
  pending_.pop_front();
  ++dropped_;
  return true;
}

std::optional<FrameSync::Ready> FrameSync::pop(double last_imu_time, std::int64_t now_ns,
                                               bool timeout) {
  if (pending_.empty()) return std::nullopt;
  const Pending& p = pending_.front();
  const bool covered = last_imu_time >= p.t_end;
  const bool waited =
      timeout && static_cast<double>(now_ns - p.ready.arrived_ns) * 1e-9 > cfg_.max_wait;
  if (!covered && !waited) return std::nullopt;
  Ready r = std::move(pending_.front().ready);
  pending_.pop_front();
  return r;
}

}  // namespace peral::odometry
