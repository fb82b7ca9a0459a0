#include "peral/sim/return_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace peral::sim {
namespace {

constexpr int kNoiseBits = 13;

/// N(0, 1) samples picked by 13 bits of a draw: one integer draw per point instead of log + sqrt.
const std::array<float, 1u << kNoiseBits>& noise_table() {
  static const auto table = [] {
    std::array<float, 1u << kNoiseBits> t{};
    Rng r(0x5EED);
    for (auto& v : t) v = static_cast<float>(r.gauss());
    return t;
  }();
  return table;
}

}  // namespace

ReturnModel::ReturnModel(ReturnModelConfig cfg)
    : cfg_(cfg),
      k_(cfg.reference_range * cfg.reference_range / std::max(1e-6, cfg.reference_reflectivity)) {
  (void)noise_table();
}

double ReturnModel::probability(double reflectivity, double cos_incidence, double range) const {
  if (!(range >= cfg_.min_range && range <= cfg_.max_range)) return 0.0;
  if (!cfg_.enabled) return 1.0;
  const double q = k_ * std::max(0.0, reflectivity) * std::abs(cos_incidence) / (range * range);
  const double qn = std::pow(q, cfg_.sharpness);
  return qn / (1.0 + qn);
}

double ReturnModel::range_sigma(double reflectivity, double cos_incidence, double range) const {
  const double c = std::clamp(std::abs(cos_incidence), 1e-3, 1.0);
  const double tan_inc = std::sqrt(1.0 - c * c) / c;
  const double fp = range * cfg_.beam_divergence * tan_inc / std::sqrt(12.0);
  const double q = k_ * std::max(1e-9, reflectivity) * c / (range * range);
  const double snr = cfg_.range_noise * std::max(1.0, std::sqrt(cfg_.precision_power / q));
  return std::sqrt(snr * snr + fp * fp);
}

double ReturnModel::range_at(double reflectivity) const {
  return std::min(cfg_.max_range, std::sqrt(k_ * std::max(0.0, reflectivity)));
}

float ReturnModel::measure(const RayHit& hit, Rng& rng) const {
  if (!hit.hit() || hit.range > cfg_.max_range || hit.range < cfg_.min_range) return -1.f;
  // One 64-bit draw: the top 13 bits pick the noise sample, the low 32 bits decide detection.
  const std::uint64_t u = rng.next();
  const float r = hit.range, c = std::min(1.f, hit.cos_incidence);
  const float q = static_cast<float>(k_) * hit.reflectivity * c / (r * r);
  if (cfg_.enabled) {
    // Lost when u >= p = q^n / (1 + q^n), i.e. q^n < u (1 + q^n); sharpness 4 avoids pow per point.
    const float qn =
        cfg_.sharpness == 4.0 ? (q * q) * (q * q) : std::pow(q, static_cast<float>(cfg_.sharpness));
    const float uf = static_cast<float>(u & 0xFFFFFFFFu) * 0x1.0p-32f;
    if (qn < uf * (1.f + qn)) return -1.f;
  }
  // sigma^2 = sigma0^2 max(1, q_s/q) + (r delta tan(theta))^2 / 12, tan^2 = (1 - c^2) / c^2.
  const float cc = std::max(c, 1e-3f),
              fp2 = r * r * static_cast<float>(cfg_.beam_divergence * cfg_.beam_divergence) *
                    (1.f - cc * cc) / (12.f * cc * cc);
  const float s0 = static_cast<float>(cfg_.range_noise);
  const float snr2 =
      s0 * s0 * std::max(1.f, static_cast<float>(cfg_.precision_power) / std::max(q, 1e-9f));
  const float sigma = std::sqrt(snr2 + fp2);
  const float m = r + sigma * noise_table()[u >> (64 - kNoiseBits)];
  if (m < cfg_.min_range || m > cfg_.max_range) return -1.f;
  return m;
}

}  // namespace peral::sim
