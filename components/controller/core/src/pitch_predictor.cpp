#include "peral/controller/pitch_predictor.hpp"

#include <cmath>
#include <numbers>

namespace peral::controller {

namespace {
struct Next {
  double theta, theta_dot;
};
Next advance(const PitchModel& m, double theta, double theta_dot, double accel, double dt) {
  const double wn = 2.0 * std::numbers::pi * m.natural_freq;
  const double acc = -2.0 * m.damping * wn * theta_dot - wn * wn * theta - wn * wn * m.gain * accel;
  const double td = theta_dot + dt * acc;  // semi-implicit Euler: velocity first
  return {theta + dt * td, td};
}
}  // namespace

double PitchPredictor::step(double accel, double dt) {
  if (!std::isfinite(accel) || !std::isfinite(dt) || dt <= 0.0) return theta_;
  const Next n = advance(m_, theta_, theta_dot_, accel, dt);
  theta_ = n.theta;
  theta_dot_ = n.theta_dot;
  return theta_;
}

double PitchPredictor::peek(double accel, double dt) const {
  if (!std::isfinite(accel) || !std::isfinite(dt) || dt <= 0.0) return theta_;
  return advance(m_, theta_, theta_dot_, accel, dt).theta;
}

void PitchPredictor::peek_state(double accel, double dt, double& theta, double& theta_dot) const {
  if (!std::isfinite(accel) || !std::isfinite(dt) || dt <= 0.0) {
    theta = theta_, theta_dot = theta_dot_;
    return;
  }
  const Next n = advance(m_, theta_, theta_dot_, accel, dt);
  theta = n.theta, theta_dot = n.theta_dot;
}

double PitchPredictor::envelope(double theta, double theta_dot) const {
  const double wn = 2.0 * std::numbers::pi * m_.natural_freq;
  return std::hypot(theta, theta_dot / wn);
}

double PitchPredictor::speed_gain(double freq_hz) const {
  // theta / v = -k wn^2 (j w) / (wn^2 - w^2 + 2 j zeta wn w)
  const double wn = 2.0 * std::numbers::pi * m_.natural_freq;
  const double w = 2.0 * std::numbers::pi * freq_hz;
  const std::complex<double> den(wn * wn - w * w, 2.0 * m_.damping * wn * w);
  return std::abs(m_.gain) * wn * wn * w / std::abs(den);
}

}  // namespace peral::controller
