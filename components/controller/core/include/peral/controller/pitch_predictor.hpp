#pragma once
// Drive-unit pitch predictor: a damped pendulum driven by the commanded forward acceleration a.
//   quasi-static: sin(theta) ~= -k a          (unit swings back, LiDAR pitches down, when accelerating)
//   dynamics:     theta'' + 2 zeta wn theta' + wn^2 theta = -wn^2 k a
// k = (A + B)/(m g l R) from the planar shell/pendulum model in DESIGN.md (linearised at theta = 0),
// wn the pitch resonance (free joint ~2 Hz; with the wheel-speed loop holding the joint ~1 Hz). Integrated with semi-implicit Euler at the control rate.
#include <complex>

namespace peral::controller {

struct PitchModel {
  // Defaults identified on the simulated sphere (R_s 0.125, M 0.4, m 1.4, l 0.06 kg/m, speed loop
  // K 0.25): k = (A - B)/(m g l R) = 0.21, resonance with the wheel-speed loop ~1 Hz, peak speed
  // gain ~5 rad/(m/s) -> zeta ~0.12.
  double gain{0.21};          ///< quasi-static k [rad per m/s^2]
  double natural_freq{1.0};   ///< pitch resonance [Hz]
  double damping{0.12};       ///< damping ratio zeta [-]
};

class PitchPredictor {
 public:
  explicit PitchPredictor(PitchModel m = {}) : m_(m) {}
  /// Advance by dt with acceleration `accel` [m/s^2]; returns the new pitch [rad].
  double step(double accel, double dt);
  /// The pitch step() would return, without changing the state.
  double peek(double accel, double dt) const;
  /// Pitch and pitch rate step() would produce.
  void peek_state(double accel, double dt, double& theta, double& theta_dot) const;
  /// Free-oscillation envelope sqrt(theta^2 + (theta_dot/wn)^2) of a state [rad].
  double envelope(double theta, double theta_dot) const;
  double pitch() const { return theta_; }
  double rate() const { return theta_dot_; }
  void reset() { theta_ = theta_dot_ = 0.0; }
  /// Steady-state |pitch / speed| for a sinusoidal speed at `freq_hz` [rad per m/s].
  double speed_gain(double freq_hz) const;
  const PitchModel& model() const { return m_; }

 private:
  PitchModel m_;
  double theta_{0.0};
  double theta_dot_{0.0};
};

}  // namespace peral::controller
