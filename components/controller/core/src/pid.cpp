#include "peral/controller/pid.hpp"

#include <algorithm>
#include <cmath>

namespace peral::controller {

double Pid::step(double e, double dt) {
  if (!std::isfinite(e) || !std::isfinite(dt) || dt <= 0.0) return 0.0;
  // Integrator clamped so that |ki * integral| <= i_limit (anti-windup).
  if (g_.ki != 0.0 && std::abs(e) <= g_.i_band) {
    const double lim = std::abs(g_.i_limit / g_.ki);
    integral_ = std::clamp(integral_ + e * dt, -lim, lim);
  }
  double d = 0.0;
  if (has_prev_ && g_.kd != 0.0) {
    const double raw = (e - prev_e_) / dt;
    const double alpha = dt / (std::max(g_.d_tau, 0.0) + dt);
    d_filt_ += alpha * (raw - d_filt_);
    d = d_filt_;
  }
  prev_e_ = e;
  has_prev_ = true;
  return g_.kp * e + g_.ki * integral_ + g_.kd * d;
}

void Pid::reset() {
  integral_ = prev_e_ = d_filt_ = 0.0;
  has_prev_ = false;
}

}  // namespace peral::controller
