#pragma once
// Small deterministic RNG (splitmix64 + polar Gaussian): identical streams on every platform and
// standard library, which std::normal_distribution does not promise.
#include <cmath>
#include <cstdint>

namespace peral::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : s_(seed ^ 0x9E3779B97F4A7C15ull) {}
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double gauss() {  ///< N(0, 1), Marsaglia's polar method (no trig)
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, q;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      q = u * u + v * v;
    } while (q >= 1.0 || q == 0.0);
    const double f = std::sqrt(-2.0 * std::log(q) / q);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
  /// Independent stream for a sub-model (LiDAR, IMU, ...).
  Rng fork(std::uint64_t salt) { return Rng(next() ^ (salt * 0xD1B54A32D192ED03ull)); }

 private:
  std::uint64_t s_;
  double spare_{0};
  bool has_spare_{false};
};

}  // namespace peral::sim
