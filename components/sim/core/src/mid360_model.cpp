#include "peral/sim/mid360_model.hpp"

#include <algorithm>
#include <cmath>

namespace peral::sim {

Mid360Model::Mid360Model(Mid360Config cfg) : cfg_(cfg) {
  const double lo = cfg_.elev_min_deg * M_PI / 180.0, hi = cfg_.elev_max_deg * M_PI / 180.0;
  el_mid_ = 0.5 * (hi + lo);
  el_amp_ = 0.5 * (hi - lo);
}

std::uint64_t Mid360Model::points_per_frame() const {
  return static_cast<std::uint64_t>(std::llround(cfg_.points_per_second / cfg_.frame_rate));
}

Eigen::Vector3f Mid360Model::direction(std::uint64_t k) const {
  const int nc = std::max(1, cfg_.channels);
  const auto c = static_cast<double>(k % static_cast<std::uint64_t>(nc));
  const double t = emission_time(k);
  // Spin phase in revolutions; fmod keeps precision for long runs.
  const double rev = std::fmod(cfg_.azimuth_rate * t, 1.0);
  const double az = 2.0 * M_PI * (rev + c / nc);
  // Elevation phase: golden-ratio offsets per channel so beams never line up.
  const double ph = std::fmod(cfg_.elevation_ratio * cfg_.azimuth_rate * t + c * 0.6180339887498949, 1.0);
  const double el = el_mid_ + el_amp_ * std::sin(2.0 * M_PI * ph);
  const double ce = std::cos(el);
  return Eigen::Vector3f(float(ce * std::cos(az)), float(ce * std::sin(az)), float(std::sin(el)));
}

float Mid360Model::measure(const RayHit& hit, Rng& rng) const {
  if (!hit.hit() || hit.range > cfg_.max_range || hit.range < cfg_.min_range) return -1.f;
  const double r = hit.range + cfg_.range_noise * rng.gauss();
  if (r < cfg_.min_range || r > cfg_.max_range) return -1.f;
  return static_cast<float>(r);
}

float Mid360Model::intensity(const RayHit& hit) {
  return std::clamp(255.f * hit.reflectivity * (0.3f + 0.7f * hit.cos_incidence), 0.f, 255.f);
}

}  // namespace peral::sim
