#pragma once
// A quadrature wheel encoder as a drive board reads it: the wheel angle counted in whole counts,
// the speed a count difference over the board's report period. Resolution 2 pi / (cpr T).
#include <cstdint>

namespace peral::sim {

class WheelEncoder {
 public:
  /// cpr: counts per wheel revolution (<= 0: exact, the speed is the true mean speed).
  explicit WheelEncoder(double cpr = 0) : cpr_(cpr) {}
  void turn(double dangle);  ///< the wheel turns by dangle [rad]
  /// Speed over the time since the last sample [rad/s]; period [s] > 0. The first sample is 0.
  double sample(double period);
  std::int64_t count() const;

 private:
  double cpr_;
  double angle_{0};  ///< [rad]
  double exact_{0};  ///< [rad] turned since the last sample (for cpr <= 0)
  std::int64_t last_{0};
  bool started_{false};
};

}  // namespace peral::sim
