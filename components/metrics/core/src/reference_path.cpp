#include "peral/metrics/reference_path.hpp"

#include <algorithm>
#include <cmath>

namespace peral::metrics {

ReferencePath::ReferencePath(double start, std::vector<RefPoint> samples)
    : start_(start), samples_(std::move(samples)) {}

std::optional<Eigen::Vector2d> ReferencePath::at(double t) const {
  if (empty()) return std::nullopt;
  const double tau = t - start_;
  if (tau < samples_.front().t || tau > samples_.back().t) return std::nullopt;
  auto hi = std::lower_bound(samples_.begin(), samples_.end(), tau,
                             [](const RefPoint& s, double v) { return s.t < v; });
  if (hi == samples_.begin()) return Eigen::Vector2d(hi->x, hi->y);
  auto lo = hi - 1;
  const double span = hi->t - lo->t;
  const double a = span > 0.0 ? (tau - lo->t) / span : 0.0;
  return Eigen::Vector2d((1 - a) * lo->x + a * hi->x, (1 - a) * lo->y + a * hi->y);
}

double ReferencePath::progress(double t) const {
  if (empty() || duration() <= 0.0) return 0.0;
  return std::clamp((t - start_ - samples_.front().t) / duration(), 0.0, 1.0);
}

}  // namespace peral::metrics
