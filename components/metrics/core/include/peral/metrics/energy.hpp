#pragma once
// Energy = integral of the motor electrical power over the run (trapezoidal rule).
#include <cstddef>

namespace peral::metrics {

class EnergyIntegral {
 public:
  /// Add a power sample [W] at time t [s]; samples out of order are ignored (counted).
  void add(double t, double power_w);
  double energy_j() const { return energy_; }
  double mean_power_w() const { return span() > 0.0 ? energy_ / span() : 0.0; }
  double span() const { return n_ > 1 ? last_t_ - first_t_ : 0.0; }
  std::size_t rejected() const { return rejected_; }

 private:
  double energy_{0.0};
  double first_t_{0.0};
  double last_t_{0.0};
  double last_p_{0.0};
  std::size_t n_{0};
  std::size_t rejected_{0};
};

}  // namespace peral::metrics
