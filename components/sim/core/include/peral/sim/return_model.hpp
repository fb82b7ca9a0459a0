#pragma once
// Whether a pulsed time-of-flight LiDAR gets a return from a surface, and how noisy its range is.
//
// Received power from an extended Lambertian target (the LiDAR equation, target larger than
// the beam): P ∝ ρ · cos θ / r². Relative to the detection threshold, calibrated so that a
// ρ_ref target at normal incidence is detected with probability ½ at r_ref:
//     q = (ρ / ρ_ref) · cos θ · (r_ref / r)²,     p(q) = qⁿ / (1 + qⁿ)
// (a soft threshold: with n = 4, p = 0.94 at twice the threshold power and 0.06 at half; in range
// at normal incidence, p = 1 / (1 + (r / r50)^(2n))). Nothing is returned beyond max_range
// (the instrument's range ceiling) or closer than min_range.
// MID360 defaults: 40 m at 10 % (datasheet), ceiling 70 m (the datasheet's 80 % figure: the r² law
// alone would give 40·√8 = 113 m for 80 %, so 70 m is a limit of the instrument, not of power).
//
// Range noise: σ² = σ_snr² + σ_fp². σ_snr = σ₀·max(1, √(q_s / q)): the datasheet precision σ₀
// holds down to the power of a 10 % target at 10 m (q_s = 16; the datasheet does not say which
// target, so this is an assumption), weaker returns have more timing jitter (∝ 1/SNR, SNR ∝ √power
// for a shot-noise-limited receiver). σ_fp is the spread of ranges across the beam footprint on an
// inclined surface, r·δ·tan θ (δ = beam divergence), as a uniform spread: σ_fp = r·δ·tan θ / √12.
// On a floor seen from 0.19 m at 4 m (θ = 87°) that is 12 cm: the beam smears over ~0.4 m of floor.
// Reuse for another instrument (e.g. a survey scanner): a different ReturnModelConfig.
#include <cstdint>

#include "peral/sim/ray_caster.hpp"
#include "peral/sim/rng.hpp"

namespace peral::sim {

struct ReturnModelConfig {
  double reference_range{
      40.0};  ///< [m] r_ref: p = ½ for ρ_ref at normal incidence (MID360 datasheet)
  double reference_reflectivity{0.10};  ///< ρ_ref [0..1] (MID360 datasheet: 40 m @ 10 %)
  double sharpness{4.0};                ///< n of the soft threshold [-] (assumption; see above)
  double max_range{70.0};               ///< [m] range ceiling (MID360 datasheet: 70 m @ 80 %)
  double min_range{0.1};                ///< [m] MID360 datasheet close-range blind zone 0.1 m
  double range_noise{0.02};             ///< σ₀ [m] MID360 datasheet: ≤ 2 cm (1σ @ 10 m)
  double beam_divergence{
      0.0049};  ///< δ [rad] 0.28°: Livox Avia / Mid-70 datasheets (assumed for the MID360)
  double precision_power{16.0};  ///< q_s [-]: σ₀ holds for q >= q_s (10 % at 10 m; assumption)
  bool enabled{true};  ///< false: every hit within [min, max] range returns (ideal sensor)
};

class ReturnModel {
 public:
  explicit ReturnModel(ReturnModelConfig cfg = {});
  const ReturnModelConfig& config() const { return cfg_; }
  /// Detection probability [0..1] of a surface of `reflectivity` hit at `range` [m] with
  /// |cos incidence| `cos_incidence`. 0 outside [min_range, max_range].
  double probability(double reflectivity, double cos_incidence, double range) const;
  /// [m] 1σ range noise for that reflectivity, incidence and range.
  double range_sigma(double reflectivity, double cos_incidence, double range) const;
  /// Measured range of a true hit, or < 0 when no return (miss, too near/far, lost). Uses one
  /// uniform and one Gaussian draw from `rng` per hit.
  float measure(const RayHit& hit, Rng& rng) const;
  /// Range at which p = ½ for `reflectivity` at normal incidence, capped at max_range [m].
  double range_at(double reflectivity) const;

 private:
  ReturnModelConfig cfg_;
  double k_;  ///< r_ref² / ρ_ref, so q = k ρ cos θ / r²
};

}  // namespace peral::sim
