#include "peral/controller/tracking_controller.hpp"

#include <cmath>

namespace peral::controller {

TrackingController::TrackingController(TrackingConfig cfg)
    : cfg_(cfg), along_(cfg.along), cross_(cfg.cross), heading_(cfg.heading) {}

void TrackingController::reset() {
  along_.reset();
  cross_.reset();
  heading_.reset();
}

TrackingResult TrackingController::step(const Pose2& robot, const RefSample& ref, double dt) {
  TrackingResult r;
  if (!all_finite(robot.x, robot.y, robot.yaw, ref.x, ref.y, ref.yaw, ref.v, ref.w, dt)) return r;
  // Errors in the frame of the reference sample.
  const double dx = ref.x - robot.x, dy = ref.y - robot.y;
  const double c = std::cos(ref.yaw), s = std::sin(ref.yaw);
  r.e_along = c * dx + s * dy;
  r.e_cross = -s * dx + c * dy;
  r.e_heading = wrap_angle(ref.yaw - robot.yaw);
  r.error = std::hypot(dx, dy);
  // Feed-forward + feedback. Cross-track feedback acts through the heading, so it needs motion
  // and flips with the driving direction.
  double v = ref.v * std::cos(r.e_heading) + along_.step(r.e_along, dt);
  double w = ref.w + heading_.step(r.e_heading, dt);
  if (std::abs(ref.v) >= cfg_.cross_min_speed) {
    w += (ref.v >= 0.0 ? 1.0 : -1.0) * cross_.step(r.e_cross, dt);
  }
  r.cmd.v = clampd(v, -cfg_.max_v, cfg_.max_v);
  r.cmd.w = clampd(w, -cfg_.max_w, cfg_.max_w);
  r.valid = true;
  return r;
}

}  // namespace peral::controller
