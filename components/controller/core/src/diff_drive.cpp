#include "peral/controller/diff_drive.hpp"

#include <algorithm>
#include <cmath>

namespace peral::controller {

WheelSpeeds DiffDrive::to_wheels(const Twist2& t) const {
  const double half = 0.5 * cfg_.wheel_track;
  return {(t.v - t.w * half) / cfg_.wheel_radius, (t.v + t.w * half) / cfg_.wheel_radius};
}

Twist2 DiffDrive::to_twist(const WheelSpeeds& w) const {
  return {0.5 * cfg_.wheel_radius * (w.left + w.right),
          cfg_.wheel_radius * (w.right - w.left) / cfg_.wheel_track};
}

WheelSpeeds DiffDrive::limit(const WheelSpeeds& desired, const WheelSpeeds& previous,
                             double dt) const {
  const double vmax = std::abs(cfg_.max_wheel_speed);
  auto sane = [vmax](double u) { return std::isfinite(u) ? std::clamp(u, -vmax, vmax) : 0.0; };
  // Any non-finite wheel voids the whole command (a half-valid command would turn on the spot).
  WheelSpeeds d = desired;
  if (!std::isfinite(d.left) || !std::isfinite(d.right)) d = {0.0, 0.0};
  // Saturation: one common scale keeps the ratio of the wheels, i.e. the commanded curvature.
  const double peak = std::max(std::abs(d.left), std::abs(d.right));
  if (peak > vmax) {
    d.left *= vmax / peak;
    d.right *= vmax / peak;
  }
  // Acceleration: one common scale of the change, so both wheels arrive together.
  const WheelSpeeds p{sane(previous.left), sane(previous.right)};
  const double step = std::isfinite(dt) && dt > 0.0 ? std::abs(cfg_.max_wheel_accel) * dt : 0.0;
  const double dl = d.left - p.left, dr = d.right - p.right;
  const double change = std::max(std::abs(dl), std::abs(dr));
  const double f = change > step ? step / change : 1.0;
  return {sane(p.left + f * dl), sane(p.right + f * dr)};
}

}  // namespace peral::controller
