#include "peral/metrics/energy.hpp"

#include <cmath>

namespace peral::metrics {

void EnergyIntegral::add(double t, double power_w) {
  if (!std::isfinite(t) || !std::isfinite(power_w) || (n_ > 0 && t < last_t_)) {
    ++rejected_;
    return;
  }
  if (n_ == 0) {
    first_t_ = t;
  } else {
    energy_ += 0.5 * (power_w + last_p_) * (t - last_t_);
  }
  last_t_ = t;
  last_p_ = power_w;
  ++n_;
}

}  // namespace peral::metrics
