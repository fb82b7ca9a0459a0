// Controller step cost (the 100 Hz loop) and the excitation generator alone.
#include <benchmark/benchmark.h>

#include <cmath>

#include "peral/controller/drive_controller.hpp"

using namespace peral::controller;

static void BM_DriveControllerStep(benchmark::State& st) {
  DriveConfig cfg;
  cfg.excitation.mode = st.range(0) ? ExcitationMode::Fixed : ExcitationMode::Off;
  DriveController dc(cfg, 1);
  std::vector<RefSample> ref;
  for (int k = 0; k <= 5000; ++k) {
    const double t = 0.02 * k, a = 0.5 * t;
    ref.push_back({t, std::sin(a), 1 - std::cos(a), std::remainder(a, 2 * M_PI), 0.5, 0.5});
  }
  dc.set_reference(ref, 0.0);
  double t = 0.0;
  for (auto _ : st) {
    t += 0.01;
    if (t > 99.0) t = 0.01;
    dc.odometry(t, t, {std::sin(0.5 * t), 1 - std::cos(0.5 * t), 0.5 * t}, 1e-4);
    benchmark::DoNotOptimize(dc.step(t));
  }
}
BENCHMARK(BM_DriveControllerStep)->Arg(0)->Arg(1);

static void BM_OscillationShaperStep(benchmark::State& st) {
  ExcitationConfig cfg;
  cfg.mode = ExcitationMode::Fixed;
  OscillationShaper sh(cfg, 1);
  ExcitationInput in;
  in.nominal_v = 0.5;
  for (auto _ : st) benchmark::DoNotOptimize(sh.step(in));
}
BENCHMARK(BM_OscillationShaperStep);

BENCHMARK_MAIN();
