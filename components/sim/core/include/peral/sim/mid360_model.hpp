#pragma once
// Livox MID360 scan pattern and measurement model.
// Pattern: `channels` beams, each spinning in azimuth at `azimuth_rate` rev/s while its
// elevation sweeps over [elev_min, elev_max] at an irrational multiple of the spin rate, so
// successive revolutions interleave: the pattern never repeats and FOV coverage keeps growing
// with integration time (as on the real sensor). The sweep is a triangle wave, so the time
// spent per degree of elevation is the same over the band: uniform density in elevation.
// Why: Livox publishes the MID360's FOV, point rate and coverage-versus-time, but no density
// curve over elevation that could be matched; a sinusoidal sweep would put 19 % of all rays in
// the lowest 5° (its turning point), more than twice a uniform spread, which would favour
// exactly the near-ground view this project measures. Uniform is the neutral choice.
// Returns (probability, range noise): ReturnModel (return_model.hpp), reflectivity and incidence
// from the world's materials.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "peral/sim/ray_caster.hpp"
#include "peral/sim/return_model.hpp"
#include "peral/sim/rng.hpp"

namespace peral::sim {

struct Mid360Config {
  double points_per_second{200000.0};          ///< [1/s] emission rate
  double frame_rate{10.0};                     ///< [Hz]
  double elev_min_deg{-7.0};                   ///< [deg]
  double elev_max_deg{52.0};                   ///< [deg]
  ReturnModelConfig returns;                   ///< detection probability, range limits, range noise
  int channels{4};                             ///< beams firing in turn
  double azimuth_rate{10.0};                   ///< [rev/s] spin rate of each beam
  double elevation_ratio{14.142135623730951};  ///< elevation sweeps per revolution (irrational)
};

class Mid360Model {
 public:
  explicit Mid360Model(Mid360Config cfg = {});
  const Mid360Config& config() const { return cfg_; }
  /// Unit direction in the LiDAR frame (x forward, z up) of emission number `k` (k >= 0).
  Eigen::Vector3f direction(std::uint64_t k) const;
  /// direction(k0 + i) for i < n, written to out[i] (same values up to float rounding, faster).
  void directions(std::uint64_t k0, std::size_t n, Eigen::Vector3f* out) const;
  /// [s] emission time of `k` since the sensor started.
  double emission_time(std::uint64_t k) const { return static_cast<double>(k) * inv_pps_; }
  std::uint64_t points_per_frame() const;
  /// Measured range from a true hit (ReturnModel: detection, range limits, noise); < 0 when lost.
  float measure(const RayHit& hit, Rng& rng) const { return returns_.measure(hit, rng); }
  const ReturnModel& returns() const { return returns_; }
  /// Intensity [0..255] from reflectivity and incidence (Lambertian) and range.
  static float intensity(const RayHit& hit);

 private:
  Eigen::Vector3f from_phases(double rev, double ph) const;
  Mid360Config cfg_;
  ReturnModel returns_;
  double inv_pps_;
  // Lookup tables (linear interpolation, ~1e-6 rad error): the pattern is generated for
  // 200k rays/s and libm trig would cost more than the ray casting itself.
  struct CosSin {
    float c, s;
  };
  std::vector<CosSin> elev_;  ///< cos/sin of the elevation at sweep phase i / N, N + 1 entries
  std::vector<CosSin> azim_;  ///< cos/sin of the azimuth 2 pi i / N
};

}  // namespace peral::sim
