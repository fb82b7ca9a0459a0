// Cost of `--profile` per callback: the thread CPU clock, the steady clock (twice each) and two
// histogram updates around an empty callback, against the same callback unmeasured.
// Run: build/bin/bench_profiler
#include <benchmark/benchmark.h>

#include <functional>

#include "profiler.hpp"

namespace {

void run(benchmark::State& state, peral::host::CallbackStats* stats) {
  int n = 0;
  std::function<void()> cb = [&n] { benchmark::DoNotOptimize(++n); };
  for (auto _ : state) {
    peral::host::CallbackTimer t(stats, stats ? peral::host::Profiler::steady_ns() : 0);
    cb();
  }
}

void BM_CallbackUnprofiled(benchmark::State& state) {
  run(state, nullptr);
}
void BM_CallbackProfiled(benchmark::State& state) {
  peral::host::Profiler p;
  run(state, p.add("c", "timer"));
}

}  // namespace

BENCHMARK(BM_CallbackUnprofiled);
BENCHMARK(BM_CallbackProfiled);
BENCHMARK_MAIN();
