// Simulator benchmarks: ray casting throughput (one core), one 20k-ray MID360 frame, and the
// simulator alone in lockstep (realtime factor) for the lab world.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "peral/sim/simulator.hpp"

using namespace peral::sim;

namespace {
const World& lab() {
  static const World w = World::load(World::resolve("lab"));
  return w;
}

std::vector<Ray> mid360_rays(std::size_t n) {
  Mid360Model m;
  std::vector<Ray> rays(n);
  for (std::size_t k = 0; k < n; ++k)
    rays[k] = {Eigen::Vector3f(-2.5f, -1.6f, 0.3f), m.direction(k)};
  return rays;
}
}  // namespace

static void BM_RayCastMid360Frame(benchmark::State& st) {
  RayCaster rc(lab().mesh);
  const auto rays = mid360_rays(20000);
  std::vector<RayHit> hits(rays.size());
  for (auto _ : st) {
    rc.cast(rays, 0.f, 40.f, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  st.counters["rays_per_s"] = benchmark::Counter(double(rays.size()) * double(st.iterations()),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RayCastMid360Frame)->Unit(benchmark::kMillisecond);

/// Same frame, rays grouped per beam (scan-line order) and cast with Embree's coherent flag.
static void BM_RayCastMid360FrameCoherent(benchmark::State& st) {
  RayCaster rc(lab().mesh);
  auto rays = mid360_rays(20000);
  std::stable_sort(rays.begin(), rays.end(), [](const Ray& a, const Ray& b) {
    return std::atan2(a.dir.y(), a.dir.x()) < std::atan2(b.dir.y(), b.dir.x());
  });
  std::vector<RayHit> hits(rays.size());
  for (auto _ : st) {
    rc.cast(rays, 0.f, 40.f, hits, true);
    benchmark::DoNotOptimize(hits.data());
  }
  st.counters["rays_per_s"] = benchmark::Counter(double(rays.size()) * double(st.iterations()),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RayCastMid360FrameCoherent)->Unit(benchmark::kMillisecond);

static void BM_RayCastRandom(benchmark::State& st) {
  RayCaster rc(lab().mesh);
  Rng rng(1);
  std::vector<Ray> rays(100000);
  for (auto& r : rays) {
    const Eigen::Vector3f o(float(-3.5 + 7 * rng.uniform()), float(-2.5 + 5 * rng.uniform()),
                            float(0.2 + 2.5 * rng.uniform()));
    r = {o,
         Eigen::Vector3f(float(rng.gauss()), float(rng.gauss()), float(rng.gauss())).normalized()};
  }
  std::vector<RayHit> hits(rays.size());
  for (auto _ : st) {
    rc.cast(rays, 0.f, 40.f, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  st.counters["rays_per_s"] = benchmark::Counter(double(rays.size()) * double(st.iterations()),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RayCastRandom)->Unit(benchmark::kMillisecond);

/// Full simulator frame: dynamics at 1 kHz, IMU, truth, 20k rays with per-point poses.
static void BM_SimulatorLabRealtimeFactor(benchmark::State& st) {
  Simulator sim(lab(), SimConfig{}, 1);
  SimOutput out;
  double t = 0;
  sim.set_wheels(10.0, 12.0);
  for (auto _ : st) {
    out.clear();
    t += 0.1;
    sim.advance_to(t, out);
    benchmark::DoNotOptimize(out.frames.data());
  }
  // Each iteration simulates 0.1 s: realtime factor = 0.1 s / wall time per iteration.
  st.counters["sim_s_per_s"] =
      benchmark::Counter(0.1 * double(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorLabRealtimeFactor)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
