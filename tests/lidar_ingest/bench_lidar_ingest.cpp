// CloudFilter cost on a MID360-sized frame (20k points, some invalid / self / out of range).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "peral/lidar_ingest/cloud_filter.hpp"

using namespace peral::lidar_ingest;

namespace {
std::vector<RawPoint> frame(int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> az(0, 6.2832f), el(-0.12f, 0.9f), r(0.05f, 45.f), u(0, 1);
  std::vector<RawPoint> pts;
  for (int i = 0; i < n; ++i) {
    const float a = az(rng), e = el(rng), d = r(rng);
    RawPoint p{d * std::cos(e) * std::cos(a), d * std::cos(e) * std::sin(a), d * std::sin(e), 50.f,
               0.1f * float(i) / float(n)};
    if (u(rng) < 0.02f) p.x = NAN;
    pts.push_back(p);
  }
  return pts;
}
}  // namespace

static void BM_CloudFilter(benchmark::State& state) {
  const auto in = frame(static_cast<int>(state.range(0)));
  CloudFilterConfig cfg;
  cfg.downsample = state.range(1) ? "voxel" : "none";
  CloudFilter f(cfg);
  std::vector<RawPoint> out;
  for (auto _ : state) {
    auto st = f.apply(in, out);
    benchmark::DoNotOptimize(st);
  }
  state.counters["points_out"] = static_cast<double>(out.size());
}
BENCHMARK(BM_CloudFilter)
    ->Args({20000, 0})
    ->Args({20000, 1})
    ->Args({80000, 0})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
