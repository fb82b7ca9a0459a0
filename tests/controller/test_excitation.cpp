// Oscillation shaping: hard bounds over 1e6 samples, zero mean, non-periodicity (autocorrelation
// and spectrum), adaptive amplitude, pitch predictor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "peral/controller/oscillation_shaper.hpp"

using namespace peral::controller;

namespace {

constexpr double kDt = 0.01;

ExcitationConfig fixed_config() {
  ExcitationConfig c;
  c.mode = ExcitationMode::Fixed;
  c.amplitude = 0.05;
  c.max_added_speed = 0.06;
  c.max_pitch = 3.0;  // signal-property tests: keep the pitch budget out of the way
  return c;
}

/// Excitation added speed with a steady nominal speed, after the amplitude has ramped up.
std::vector<double> run(const ExcitationConfig& c, std::size_t n, std::uint64_t seed = 42) {
  OscillationShaper sh(c, seed);
  ExcitationInput in;
  in.dt = kDt;
  in.nominal_v = 0.5;
  for (int i = 0; i < 500; ++i) sh.step(in);
  std::vector<double> out(n);
  for (auto& v : out) v = sh.step(in).added_v;
  return out;
}

void fft(std::vector<std::complex<double>>& a) {  // in-place radix-2
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::complex<double> wl =
        std::polar(1.0, -2.0 * std::numbers::pi / static_cast<double>(len));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0);
      for (std::size_t k = 0; k < len / 2; ++k, w *= wl) {
        const auto u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
      }
    }
  }
}

/// Largest share of the total power in one DFT bin (Hann window).
double max_line_share(const std::vector<double>& x) {
  std::vector<std::complex<double>> a(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    a[i] = x[i] * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * double(i) / double(x.size() - 1)));
  fft(a);
  double total = 0.0, peak = 0.0;
  for (std::size_t k = 1; k < x.size() / 2; ++k) {
    const double p = std::norm(a[k]);
    total += p;
    peak = std::max(peak, p);
  }
  return peak / total;
}

/// max |R(tau)| / R(0) for lags in [lag0, lag1] samples.
double max_autocorrelation(const std::vector<double>& x, std::size_t lag0, std::size_t lag1,
                           std::size_t stride) {
  double r0 = 0.0;
  for (double v : x) r0 += v * v;
  double worst = 0.0;
  for (std::size_t lag = lag0; lag <= lag1; lag += stride) {
    double r = 0.0;
    for (std::size_t i = 0; i + lag < x.size(); ++i) r += x[i] * x[i + lag];
    worst = std::max(worst, std::abs(r) / r0 * double(x.size()) / double(x.size() - lag));
  }
  return worst;
}

}  // namespace

TEST(PitchPredictor, QuasiStaticAndResonantGain) {
  PitchModel m;
  PitchPredictor p(m);
  for (int i = 0; i < 2000; ++i) p.step(0.5, kDt);
  EXPECT_NEAR(p.pitch(), -m.gain * 0.5,
              1e-3);  // accelerating: COM leans forward, LiDAR nose up (< 0)
  const double wn = 2.0 * std::numbers::pi * m.natural_freq;
  EXPECT_NEAR(p.speed_gain(m.natural_freq), m.gain * wn / (2.0 * m.damping), 1e-9);
  EXPECT_LT(p.speed_gain(0.1), p.speed_gain(m.natural_freq));
}

TEST(PitchPredictor, ModelAndBandFollowTheRobotsOwnParameters) {
  // PLATFORMS.md sphere: A = 0.0343, B = 0.00838, C = 0.00737 -> k = 0.315, locked mode 0.82 Hz.
  const SphereModel s;
  const PitchModel m = pitch_model(s, 0.12);
  EXPECT_NEAR(m.gain, 0.315, 0.002);
  EXPECT_NEAR(m.natural_freq, 0.818, 0.003);
  const PitchModel d;  // the struct defaults are these numbers, rounded
  EXPECT_NEAR(d.gain, m.gain, 0.002);
  EXPECT_NEAR(d.natural_freq, m.natural_freq, 0.005);
  // A heavier drive unit (l larger) raises the mode and the band moves with it.
  SphereModel heavy = s;
  heavy.unit_com_offset = 0.07;
  EXPECT_GT(pitch_model(heavy, 0.12).natural_freq, m.natural_freq);
  const Band b = half_power_band(m);
  PitchPredictor p(m);
  const double peak = p.speed_gain(m.natural_freq);
  EXPECT_NEAR(p.speed_gain(b.low), peak / std::sqrt(2.0), 1e-3 * peak);  // -3 dB edges
  EXPECT_NEAR(p.speed_gain(b.high), peak / std::sqrt(2.0), 1e-3 * peak);
  ExcitationConfig c;
  c.pitch = m;
  c.mode = ExcitationMode::Fixed;
  OscillationShaper sh(c, 1);
  EXPECT_NEAR(sh.band().low, b.low, 1e-12);
  for (double f : sh.frequencies()) {
    EXPECT_GE(f, b.low - 1e-9);
    EXPECT_LE(f, b.high + 1e-9);
  }
}

TEST(OscillationShaper, MeasuredPitchCorrectsThePredictor) {
  // The predictor says 0, the odometry measured 0.1 rad 0.05 s ago: the bound now works from the
  // measured state and the excitation cannot push the real pitch further.
  ExcitationConfig c;
  c.mode = ExcitationMode::Fixed;
  c.amplitude = c.max_added_speed;
  OscillationShaper sh(c, 3);
  ExcitationInput in;
  in.nominal_v = 0.3;
  for (int i = 0; i < 100; ++i) sh.step(in);
  const double before = sh.step(in).predicted_pitch;
  sh.observe_pitch(before + 0.2, 0.0, 0.05);
  const ExcitationOutput o = sh.step(in);
  EXPECT_NEAR(o.predicted_pitch, before + 0.2, 0.05);
  EXPECT_LE(std::abs(o.predicted_pitch), c.max_pitch + 1e-9);
}

TEST(OscillationShaper, BoundsHoldOverAMillionSamples) {
  ExcitationConfig c = fixed_config();
  c.amplitude = 1.0;  // asks for far more than allowed
  c.max_pitch = 0.2;
  for (std::uint64_t seed : {5u, 6u, 7u}) {
    OscillationShaper sh(c, seed);
    ExcitationInput in;
    in.dt = kDt;
    double peak_pitch = 0.0;
    for (int i = 0; i < 1000000; ++i) {
      // Slowly varying nominal speed with gentle ramps (what the tracker commands).
      in.nominal_v = 0.45 + 0.05 * std::sin(i * kDt * 0.3) + 0.05 * std::sin(i * kDt * 1.1);
      const ExcitationOutput o = sh.step(in);
      peak_pitch = std::max(peak_pitch, std::abs(o.predicted_pitch));
      ASSERT_LE(std::abs(o.added_v), c.max_added_speed) << i;
      ASSERT_LE(std::abs(o.predicted_pitch), c.max_pitch + 1e-12) << seed << " " << i;
      ASSERT_LE(o.amplitude, c.max_added_speed) << i;
    }
    EXPECT_GT(peak_pitch, 0.5 * c.max_pitch);  // the bound is used, not trivially far away
    EXPECT_EQ(sh.pitch_infeasible(), 0u);
  }
}

TEST(OscillationShaper, ZeroMeanOverWindows) {
  const ExcitationConfig c = fixed_config();
  const auto x = run(c, 600000);
  const std::size_t window =
      12000;  // 120 s: the band now sits lower (0.73-0.92 Hz), beats are slower
  double worst = 0.0;
  for (std::size_t s = 0; s + window <= x.size(); s += window) {
    double m = 0.0;
    for (std::size_t i = s; i < s + window; ++i) m += x[i];
    worst = std::max(worst, std::abs(m / window));
  }
  EXPECT_LT(worst, 0.03 * c.amplitude);
  double rms = 0.0;
  for (double v : x) rms += v * v;
  EXPECT_GT(std::sqrt(rms / double(x.size())), 0.2 * c.amplitude);  // it is not just zero
}

TEST(OscillationShaper, NotPeriodic) {
  const ExcitationConfig c = fixed_config();
  const auto x = run(c, 1 << 16);
  // Autocorrelation decays: beyond 3 s no lag up to 100 s correlates noticeably.
  EXPECT_LT(max_autocorrelation(x, 300, 10000, 7), 0.25);
  // No single spectral line dominates (a pure sine puts ~1/3 of the power in one Hann bin).
  const double share = max_line_share(x);
  EXPECT_LT(share, 0.05);
  // The same checks flag a periodic signal, so they can fail.
  std::vector<double> sine(x.size());
  for (std::size_t i = 0; i < sine.size(); ++i)
    sine[i] = std::sin(2.0 * std::numbers::pi * 1.7 * double(i) * kDt);
  EXPECT_GT(max_line_share(sine), 0.2);
  EXPECT_GT(max_autocorrelation(sine, 300, 10000, 7), 0.9);
}

TEST(OscillationShaper, DeterministicPerSeedAndDifferentAcrossSeeds) {
  const ExcitationConfig c = fixed_config();
  EXPECT_EQ(run(c, 1000, 9), run(c, 1000, 9));
  EXPECT_NE(run(c, 1000, 9), run(c, 1000, 10));
}

TEST(OscillationShaper, OffAndDisabledAddNothing) {
  ExcitationConfig c = fixed_config();
  c.mode = ExcitationMode::Off;
  for (double v : run(c, 5000)) ASSERT_EQ(v, 0.0);
  c.mode = ExcitationMode::Fixed;
  OscillationShaper sh(c, 1);
  ExcitationInput in;
  in.enabled = false;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(sh.step(in).added_v, 0.0);
}

TEST(OscillationShaper, AdaptiveFollowsPerceptionNeedErrorAndCurvature) {
  ExcitationConfig c;
  c.mode = ExcitationMode::Adaptive;
  OscillationShaper sh(c, 1);
  ExcitationInput in;
  in.coverage = 0.2;
  const double low_cov = sh.requested_amplitude(in);
  EXPECT_NEAR(low_cov, c.adaptive_max, 1e-12);
  in.coverage = 0.8;
  const double mid_cov = sh.requested_amplitude(in);
  in.coverage = 0.99;
  EXPECT_NEAR(sh.requested_amplitude(in), c.adaptive_min, 1e-12);
  EXPECT_LT(mid_cov, low_cov);
  EXPECT_GT(mid_cov, 0.0);
  in.coverage = 0.2;
  in.tracking_error = 0.5 * c.error_limit;
  EXPECT_NEAR(sh.requested_amplitude(in), 0.5 * c.adaptive_max, 1e-12);
  in.tracking_error = 0.0;
  in.curvature = c.curvature_limit;
  EXPECT_NEAR(sh.requested_amplitude(in), 0.0, 1e-12);
  in.curvature = std::nan("");
  EXPECT_EQ(sh.requested_amplitude(in), 0.0);
}
