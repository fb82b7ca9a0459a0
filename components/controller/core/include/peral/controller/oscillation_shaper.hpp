#pragma once
// Oscillation shaping: a bounded, zero-mean, non-periodic speed excitation superimposed on the
// nominal command so the drive unit (and the LiDAR on it) pitches and sweeps the near ground.
//
// Signal: s(t) = sum_i w_i sin(phi_i(t)), sum_i w_i = 1, so |s| <= 1. Frequencies f_i are spread
// over [band_low, band_high] (default: the half-power band of the pitch model's resonance, so the
// band follows the robot's own parameters) with seeded jitter, phases start at seeded
// random values, and each phase also diffuses (phi_i += 2 pi f_i dt + sqrt(2 pi linewidth dt)
// N(0,1)): every line gets a Lorentzian width `linewidth`, so the autocorrelation decays like
// exp(-pi linewidth |tau|) and no spectral line dominates; the signal never repeats.
//
// Bounds, in this order:
//  1. amplitude <= max_added_speed, and amplitude * sum_i w_i |H(f_i)| <= pitch_margin * max_pitch
//     - |predicted nominal pitch| (steady-state budget, H = speed -> pitch of PitchPredictor);
//  2. per step, the added speed is projected onto {|dv| <= max_added_speed}, onto the set of dv for
//     which the one-step predicted total pitch stays within max_pitch (hard clamp), and inside that
//     onto the set keeping the predictor's free-oscillation envelope within envelope_share *
//     max_pitch (so the unit's momentum cannot carry it past the bound on a later step). When the
//     nominal command alone breaks the bound, excitation may only reduce |pitch| and
//     `pitch_infeasible` counts it. The predictor's state is reset to the measured pitch whenever
//     one arrives (observe_pitch), so model error cannot accumulate between measurements.
// Adaptive mode: amplitude = min + (max - min) * need * f_err * f_curv with need from near-ground
// coverage (1 when unknown), f_err = 1 - err/error_limit, f_curv = 1 - |kappa|/curvature_limit
// (clamped).
#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "peral/controller/pitch_predictor.hpp"

namespace peral::controller {

enum class ExcitationMode : std::uint8_t { Off = 0, Fixed = 1, Adaptive = 2 };

struct ExcitationConfig {
  ExcitationMode mode{ExcitationMode::Off};
  double amplitude{0.06};          ///< fixed-mode amplitude (peak of s) [m/s]
  double max_added_speed{0.08};    ///< hard bound on |added v| [m/s]
  double yaw_amplitude{0.0};       ///< added yaw-rate amplitude per unit amplitude [rad/s per m/s]
  double max_added_yaw_rate{0.5};  ///< hard bound on |added w| [rad/s]
  double max_pitch{0.26};          ///< hard bound on predicted unit pitch [rad]
  double pitch_margin{1.0};  ///< fraction of max_pitch the worst-case steady-state budget may use
  double envelope_share{
      0.70};  ///< fraction of max_pitch the predictor's free-oscillation envelope may reach
  double band_low{0.0};          ///< [Hz]; <= 0 (with band_high <= 0): half_power_band(pitch)
  double band_high{0.0};         ///< [Hz]
  int components{5};             ///< number of sinusoids
  double linewidth{0.2};         ///< phase-diffusion line width [Hz]
  double amplitude_rise{0.05};   ///< max amplitude increase rate [m/s per s] (decrease is instant)
  double adaptive_min{0.0};      ///< [m/s]
  double adaptive_max{0.06};     ///< [m/s]
  double coverage_target{0.95};  ///< need = 0 at or above this near-ground coverage [0..1]
  double coverage_full_need{0.5};  ///< need = 1 at or below this coverage [0..1]
  double error_limit{0.08};        ///< tracking error at which adaptive excitation is 0 [m]
  double curvature_limit{4.0};     ///< path curvature at which adaptive excitation is 0 [1/m]
  PitchModel pitch;
};

struct ExcitationInput {
  double dt{0.01};             ///< [s]
  double nominal_v{0.0};       ///< nominal forward speed command [m/s]
  double coverage{-1.0};       ///< near-ground coverage around the robot [0..1]; < 0 unknown
  double tracking_error{0.0};  ///< [m]
  double curvature{0.0};       ///< [1/m]
  bool enabled{true};          ///< false: stopped / manual -> no excitation, state decays
};

struct ExcitationOutput {
  double amplitude{0.0};        ///< amplitude in effect [m/s]
  double added_v{0.0};          ///< [m/s]
  double added_w{0.0};          ///< [rad/s]
  double predicted_pitch{0.0};  ///< total (nominal + excitation) predicted pitch [rad]
  double phase{0.0};            ///< phase of the first component [rad]
};

class OscillationShaper {
 public:
  OscillationShaper(ExcitationConfig cfg, std::uint64_t seed);
  ExcitationOutput step(const ExcitationInput& in);
  /// The LiDAR pitch as measured on board (odometry attitude, > 0 nose down) and its rate, taken
  /// `age` seconds ago: the residual against what the predictor said at that time is added to its
  /// current state, so the pitch bound holds for the real unit, not only the model.
  void observe_pitch(double pitch, double rate, double age);
  /// The band in effect [Hz] (configured, or derived from the pitch model).
  Band band() const { return band_; }
  /// Amplitude the current inputs ask for, before bounds and slew [m/s].
  double requested_amplitude(const ExcitationInput& in) const;
  const ExcitationConfig& config() const { return cfg_; }
  const std::vector<double>& frequencies() const { return freq_; }
  std::uint64_t pitch_infeasible() const { return pitch_infeasible_; }
  std::uint64_t pitch_clamped() const { return pitch_clamped_; }
  void reset_motion();

 private:
  double signal(std::vector<double>& phases, double dt);
  ExcitationConfig cfg_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::vector<double> freq_, weight_, phase_, phase_w_;
  double band_gain_{0.0};  ///< sum_i w_i |H(f_i)| [rad per m/s]
  Band band_;
  double amplitude_{0.0};
  double prev_total_v_{0.0};
  double prev_nominal_v_{0.0};
  double prev_added_{0.0};
  bool has_prev_{false};
  PitchPredictor total_, nominal_;
  struct Past {
    double t, theta, theta_dot;
  };
  std::deque<Past> history_;  ///< predicted states of the last ~2 s, for delayed measurements
  double t_{0.0};             ///< [s] sum of step dt
  std::uint64_t pitch_infeasible_{0}, pitch_clamped_{0};
};

}  // namespace peral::controller
