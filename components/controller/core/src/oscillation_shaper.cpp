#include "peral/controller/oscillation_shaper.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "peral/controller/types.hpp"

namespace peral::controller {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Envelope bound (ExcitationConfig::envelope_share of max_pitch). The margin covers what the
// second-order predictor does not model: the wheel-speed loop applies a commanded acceleration
// with a lag, the serial link and the board's 10 ms speed loop delay it further, and the deadband
// and creep slip distort it, so commands already sent keep pushing after the bound reacts
// (measured with the true attitude fed back, figure-8 / circle / oval x 2 seeds,
// ExcitationPitchLimitBoundsTheActualLidarPitch: with an ideal drive 0.95 let the real pitch
// reach 0.308 rad against 0.26 and 0.80 kept it <= 0.252; with the drive as built,
// components/sim/PLATFORMS.md, 0.80 reaches 0.284, 0.75 0.287, 0.70 <= 0.237).
struct Interval {
  double lo, hi;
};
Interval intersect(Interval a, Interval b) {
  return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
}
}  // namespace

OscillationShaper::OscillationShaper(ExcitationConfig cfg, std::uint64_t seed)
    : cfg_(cfg), rng_(seed ^ 0x9e3779b97f4a7c15ULL), total_(cfg.pitch), nominal_(cfg.pitch) {
  const int n = std::max(1, cfg_.components);
  band_ =
      cfg_.band_low > 0.0 && cfg_.band_high > 0.0
          ? Band{std::min(cfg_.band_low, cfg_.band_high), std::max(cfg_.band_low, cfg_.band_high)}
          : half_power_band(cfg_.pitch);
  const double lo = band_.low, hi = band_.high;
  std::uniform_real_distribution<double> jitter(-0.35, 0.35), phase(0.0, kTwoPi);
  for (int i = 0; i < n; ++i) {
    // Evenly spread over the band with random jitter: the ratios are irrational in practice.
    freq_.push_back(std::max(1e-3, lo + (hi - lo) * (i + 0.5 + jitter(rng_)) / n));
    weight_.push_back(1.0 / n);
    phase_.push_back(phase(rng_));
    phase_w_.push_back(phase(rng_));
  }
  for (int i = 0; i < n; ++i) band_gain_ += weight_[i] * total_.speed_gain(freq_[i]);
}

double OscillationShaper::requested_amplitude(const ExcitationInput& in) const {
  switch (cfg_.mode) {
    case ExcitationMode::Off:
      return 0.0;
    case ExcitationMode::Fixed:
      return std::max(0.0, cfg_.amplitude);
    case ExcitationMode::Adaptive: {
      double need = 1.0;  // unknown coverage: excite
      if (std::isfinite(in.coverage) && in.coverage >= 0.0) {
        const double span = std::max(1e-6, cfg_.coverage_target - cfg_.coverage_full_need);
        need = clampd((cfg_.coverage_target - in.coverage) / span, 0.0, 1.0);
      }
      const double fe =
          std::isfinite(in.tracking_error)
              ? clampd(1.0 - std::abs(in.tracking_error) / std::max(1e-6, cfg_.error_limit), 0.0,
                       1.0)
              : 0.0;
      const double fk =
          std::isfinite(in.curvature)
              ? clampd(1.0 - std::abs(in.curvature) / std::max(1e-6, cfg_.curvature_limit), 0.0,
                       1.0)
              : 0.0;
      return std::max(0.0,
                      cfg_.adaptive_min + (cfg_.adaptive_max - cfg_.adaptive_min) * need * fe * fk);
    }
  }
  return 0.0;
}

double OscillationShaper::signal(std::vector<double>& phases, double dt) {
  double s = 0.0;
  const double diffusion = std::sqrt(kTwoPi * std::max(0.0, cfg_.linewidth) * dt);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    phases[i] = std::fmod(phases[i] + kTwoPi * freq_[i] * dt + diffusion * gauss_(rng_), kTwoPi);
    s += weight_[i] * std::sin(phases[i]);
  }
  return s;
}

void OscillationShaper::observe_pitch(double pitch, double rate, double age) {
  if (!std::isfinite(pitch) || !std::isfinite(rate) || !std::isfinite(age) || age < 0.0) return;
  double th = total_.pitch(), td = total_.rate();  // no history yet: compare with the present
  const double t_meas = t_ - age;
  for (auto it = history_.rbegin(); it != history_.rend(); ++it)
    if (it->t <= t_meas + 1e-9) {
      th = it->theta, td = it->theta_dot;
      break;
    }
  total_.set_state(total_.pitch() + (pitch - th), total_.rate() + (rate - td));
}

void OscillationShaper::reset_motion() {
  total_.reset();
  nominal_.reset();
  history_.clear();
  has_prev_ = false;
  amplitude_ = 0.0;
}

ExcitationOutput OscillationShaper::step(const ExcitationInput& in) {
  ExcitationOutput out;
  if (!std::isfinite(in.dt) || in.dt <= 0.0 || in.dt > 1.0) {
    out.predicted_pitch = total_.pitch();
    return out;
  }
  const double dt = in.dt;
  const double v_nom = std::isfinite(in.nominal_v) ? in.nominal_v : 0.0;
  if (!has_prev_) prev_total_v_ = prev_nominal_v_ = v_nom;
  has_prev_ = true;

  // 1. Amplitude: request, speed bound, steady-state pitch budget; rise rate-limited.
  const bool on = in.enabled && cfg_.mode != ExcitationMode::Off;
  const double vmax = std::max(0.0, cfg_.max_added_speed);
  const double lim = std::max(0.0, cfg_.max_pitch);
  double target = on ? std::min(requested_amplitude(in), vmax) : 0.0;
  if (band_gain_ > 0.0)
    target = std::min(
        target, std::max(0.0, cfg_.pitch_margin * lim - std::abs(nominal_.pitch())) / band_gain_);
  amplitude_ = target < amplitude_
                   ? target
                   : std::min(target, amplitude_ + std::max(0.0, cfg_.amplitude_rise) * dt);

  // 2. Raw excitation; the phases run continuously so switching on/off never restarts a pattern.
  const bool generate = cfg_.mode != ExcitationMode::Off;
  const double sv = generate ? signal(phase_, dt) : 0.0;
  const double sw = generate && cfg_.yaw_amplitude != 0.0 ? signal(phase_w_, dt) : 0.0;
  double added = on ? amplitude_ * sv : 0.0;

  // 3. Hard projection. The next state is affine in `added`: theta = th0 + b_th * added,
  // theta' = td0 + b_td * added. Two sets of admissible `added`:
  //   one-step: |theta| <= max_pitch (the hard bound);
  //   envelope: theta^2 + (theta'/wn)^2 <= (envelope_share * max_pitch)^2, so the unit's momentum
  //             can never carry it past the bound later (a one-step clamp alone cannot see that).
  // Use envelope within one-step within the speed bound; fall back outward when a set is empty.
  if (on) {
    const double a0 = (v_nom - prev_total_v_) / dt;
    double th0, td0, th1, td1;
    total_.peek_state(a0, dt, th0, td0);
    total_.peek_state(a0 + 1.0 / dt, dt, th1, td1);
    const double b_th = th1 - th0, b_td = td1 - td0;
    Interval speed{-vmax, vmax};
    Interval step = speed;
    if (std::abs(th0) <= lim && b_th != 0.0) {
      double p1 = (-lim - th0) / b_th, p2 = (lim - th0) / b_th;
      if (p1 > p2) std::swap(p1, p2);
      step = intersect(speed, {p1, p2});
    } else if (b_th != 0.0) {
      // The nominal command alone exceeds the bound: excitation may only reduce |theta|.
      ++pitch_infeasible_;
      const double other = -2.0 * th0 / b_th;
      step = intersect(speed, {std::min(0.0, other), std::max(0.0, other)});
    }
    const double wn2 = std::pow(2.0 * std::numbers::pi * cfg_.pitch.natural_freq, 2);
    const double e_lim = std::clamp(cfg_.envelope_share, 0.0, 1.0) * lim;
    const double qa = b_th * b_th + b_td * b_td / wn2, qb = 2.0 * (th0 * b_th + td0 * b_td / wn2),
                 qc = th0 * th0 + td0 * td0 / wn2 - e_lim * e_lim;
    Interval use = step;
    const double disc = qb * qb - 4.0 * qa * qc;
    bool env_ok = false;
    if (qa > 0.0 && disc >= 0.0) {
      const Interval env =
          intersect(step, {(-qb - std::sqrt(disc)) / (2 * qa), (-qb + std::sqrt(disc)) / (2 * qa)});
      if (env.lo <= env.hi) use = env, env_ok = true;
    }
    if (use.lo > use.hi) use = speed;
    if (!env_ok && qa > 0.0) {
      // No admissible excitation keeps the envelope inside: take the one that shrinks it most
      // (the vertex of the quadratic), within the hard bounds, instead of any.
      const double best = clampd(-qb / (2 * qa), use.lo, use.hi);
      use = {best, best};
    }
    const double c = clampd(added, use.lo, use.hi);
    if (c != added) ++pitch_clamped_;
    added = c;
  }
  out.added_v = added;
  out.added_w = on ? clampd(amplitude_ * cfg_.yaw_amplitude * sw,
                            -std::abs(cfg_.max_added_yaw_rate), std::abs(cfg_.max_added_yaw_rate))
                   : 0.0;

  // 4. Advance the predictors with what is actually commanded.
  out.predicted_pitch = total_.step((v_nom + added - prev_total_v_) / dt, dt);
  nominal_.step((v_nom - prev_nominal_v_) / dt, dt);
  prev_total_v_ = v_nom + added;
  prev_nominal_v_ = v_nom;
  t_ += dt;
  history_.push_back({t_, total_.pitch(), total_.rate()});
  if (history_.size() > 256) history_.pop_front();
  out.amplitude = amplitude_;
  out.phase = phase_.empty() ? 0.0 : phase_[0];
  return out;
}

}  // namespace peral::controller
