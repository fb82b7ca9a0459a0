#pragma once
// Drive-unit pitch predictor: a damped pendulum driven by the commanded forward acceleration a.
// theta is the LiDAR pitch in the ROS sense (> 0 nose down, = sim/ground_truth unit_pitch):
//   quasi-static: theta ~= -k a   (the unit's COM leans into the acceleration, LiDAR nose up)
//   dynamics:     theta'' + 2 zeta wn theta' + wn^2 theta = -wn^2 k a
// k = (A - B)/(m g l R) from the planar shell/pendulum model (components/sim/DYNAMICS.md,
// linearised at 0), wn the pitch mode the closed wheel-speed loop excites: the locked-wheel mode
// sqrt(m g l / (A - 2B + C)). pitch_model() computes both from the robot's own model parameters
// (the controller's config; it never reads the simulator's). Semi-implicit Euler at the control
// rate.
#include <complex>

namespace peral::controller {

struct PitchModel {
  // Defaults: pitch_model(SphereModel{}) rounded (the PLATFORMS.md build); zeta identified on the
  // earlier sim sphere (peak speed gain ~5 rad/(m/s) at resonance), not re-identified.
  double gain{0.315};         ///< quasi-static k [rad per m/s^2]
  double natural_freq{0.82};  ///< pitch resonance [Hz]
  double damping{0.12};       ///< damping ratio zeta [-]
};

/// The robot's own model (its CAD / mass budget), as the controller's config states it.
struct SphereModel {
  double shell_radius{0.125};      ///< R [m]
  double shell_mass{0.589};        ///< M [kg]
  double unit_mass{1.211};         ///< m [kg]
  double unit_com_offset{0.0553};  ///< l [m] below the shell centre
  double unit_inertia{0.00366};    ///< I_p [kg m^2] about the unit's COM, pitch axis
  double gravity{9.81};            ///< [m/s^2]
};

/// k = (A - B)/(m g l R), natural_freq = locked-wheel mode sqrt(m g l/(A - 2B + C)) / 2 pi, with
/// A = 2/3 M R^2 + (M+m) R^2, B = m R l, C = I_p + m l^2; damping as given.
PitchModel pitch_model(const SphereModel& s, double damping);
struct Band {
  double low{0}, high{0};  ///< [Hz]
};
/// Half-power (-3 dB) band of the speed -> pitch response around its resonance:
/// f_n (sqrt(1 + zeta^2) -+ zeta), where the excitation buys the most pitch per added speed.
Band half_power_band(const PitchModel& m);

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
  /// Restart from a measured state (pitch [rad], rate [rad/s]); non-finite values are ignored.
  void set_state(double theta, double theta_dot);
  /// Steady-state |pitch / speed| for a sinusoidal speed at `freq_hz` [rad per m/s].
  double speed_gain(double freq_hz) const;
  const PitchModel& model() const { return m_; }

 private:
  PitchModel m_;
  double theta_{0.0};
  double theta_dot_{0.0};
};

}  // namespace peral::controller
