#include "peral/sim/wheel_encoder.hpp"

#include <cmath>

namespace peral::sim {

void WheelEncoder::turn(double dangle) {
  angle_ += dangle;
  exact_ += dangle;
}

std::int64_t WheelEncoder::count() const {
  return static_cast<std::int64_t>(std::floor(angle_ * cpr_ / (2 * M_PI)));
}

double WheelEncoder::sample(double period) {
  if (cpr_ <= 0) {
    const double u = started_ ? exact_ / period : 0.0;
    exact_ = 0;
    started_ = true;
    return u;
  }
  const std::int64_t c = count();
  const double u = started_ ? static_cast<double>(c - last_) * 2 * M_PI / (cpr_ * period) : 0.0;
  last_ = c;
  started_ = true;
  return u;
}

}  // namespace peral::sim
