#include "peral/lidar_ingest/mount_derotator.hpp"

#include <cmath>

namespace peral::lidar_ingest {

MountDerotator::MountDerotator(MountConfig cfg) : rate_(cfg.rate) {
  const double n =
      std::sqrt(cfg.axis[0] * cfg.axis[0] + cfg.axis[1] * cfg.axis[1] + cfg.axis[2] * cfg.axis[2]);
  enabled_ = std::isfinite(n) && n > 1e-12 && std::isfinite(rate_);
  if (enabled_) u_ = {cfg.axis[0] / n, cfg.axis[1] / n, cfg.axis[2] / n};
}

double MountDerotator::angle(double t) const {
  const double a = std::fmod(rate_ * t, 2.0 * M_PI);
  return a < 0 ? a + 2.0 * M_PI : a;
}

std::size_t MountDerotator::apply(double stamp, std::vector<RawPoint>& pts) const {
  if (!enabled_) return 0;
  // Reduce the (possibly epoch-sized) frame angle once; per point add rate * t_i in double.
  const double a0 = angle(stamp);
  const double ux = u_[0], uy = u_[1], uz = u_[2];
  std::size_t n = 0;
  for (auto& p : pts) {
    if (!std::isfinite(p.t)) continue;
    const double a = a0 + rate_ * double(p.t), c = std::cos(a), s = std::sin(a);
    // Rodrigues: R v = v c + (u x v) s + u (u . v)(1 - c).
    const double x = p.x, y = p.y, z = p.z, d = (ux * x + uy * y + uz * z) * (1.0 - c);
    p.x = static_cast<float>(x * c + (uy * z - uz * y) * s + ux * d);
    p.y = static_cast<float>(y * c + (uz * x - ux * z) * s + uy * d);
    p.z = static_cast<float>(z * c + (ux * y - uy * x) * s + uz * d);
    ++n;
  }
  return n;
}

}  // namespace peral::lidar_ingest
