#include "peral/controller/pitch_predictor.hpp"

#include <algorithm>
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

PitchModel pitch_model(const SphereModel& s, double damping) {
  const double R = s.shell_radius, M = s.shell_mass, m = s.unit_mass, l = s.unit_com_offset;
  const double A = 2.0 / 3.0 * M * R * R + (M + m) * R * R, B = m * R * l,
               C = s.unit_inertia + m * l * l;
  PitchModel pm;
  pm.gain = (A - B) / (m * s.gravity * l * R);
  pm.natural_freq = std::sqrt(m * s.gravity * l / (A - 2.0 * B + C)) / (2.0 * std::numbers::pi);
  pm.damping = damping;
  return pm;
}

Band half_power_band(const PitchModel& m) {
  const double z = std::max(0.0, m.damping), r = std::sqrt(1.0 + z * z);
  return {m.natural_freq * (r - z), m.natural_freq * (r + z)};
}

void PitchPredictor::set_state(double theta, double theta_dot) {
  if (!std::isfinite(theta) || !std::isfinite(theta_dot)) return;
  theta_ = theta;
  theta_dot_ = theta_dot;
}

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
