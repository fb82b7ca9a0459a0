// Mapping benchmarks: map update per 20k-point frame (fast path vs OcTree::insertPointCloud) on
// a synthetic lab and on a real 10-minute drive through the simulated tactical hall (steady
// state, tail, memory growth), completeness against a ~1M-voxel reference, the detector.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>

#include "peral/mapping/completeness_evaluator.hpp"
#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "synthetic_scene.hpp"
#include "trajectory_frames.hpp"

using namespace peral::mapping;
using peral::mapping::testing::Scene;

namespace {

struct Frame {
  std::vector<Eigen::Vector3f> pts;
  Eigen::Vector3f origin;
};

// Sensor on a figure-8 through the lab at 0.5 m/s, 10 Hz, LiDAR 0.3 m up, pitch oscillating
// +-12 deg at 0.7 Hz (the excitation), MID360-like elevation band -7..52 deg, 20k rays.
std::vector<Frame> lab_frames(int n, unsigned seed = 1) {
  static Scene lab = [] {
    Scene s;
    s.lab();
    return s;
  }();
  std::mt19937 rng(seed);
  std::vector<Frame> frames;
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 * i, w = 0.5 / 2.0;  // figure-8 of 2 m radius lobes
    const Eigen::Vector3d o(2.0 * std::sin(w * t), 2.0 * std::sin(w * t) * std::cos(w * t), 0.3);
    const double pitch = 12.0 * std::sin(2 * M_PI * 0.7 * t);
    frames.push_back({lab.scan(o, 20000, rng, -7 - pitch, 52 - pitch, 0.02), o.cast<float>()});
  }
  return frames;
}

const std::vector<Frame>& frames30() {
  static const auto f = lab_frames(30);
  return f;
}

// Thread CPU time [ms]: the machine is shared, wall time would measure the neighbours.
double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

void run_update(benchmark::State& state, bool plain, bool all_rays = false,
                bool see_through = false) {
  const auto& frames = frames30();
  std::vector<double> ms, cpu;
  std::size_t free_updates = 0, occ_updates = 0, st_steps = 0, st_blocks = 0;
  for (auto _ : state) {
    MapperConfig cfg;
    cfg.plain = plain;
    cfg.see_through = see_through;
    if (all_rays) {  // same work as insertPointCloud: every ray, up to max_range
      cfg.carve_rays = 0;
      cfg.carve_range = cfg.max_range;
      cfg.carve_end_margin = 0;
    }
    OccupancyMapper m(cfg);
    for (const auto& f : frames) {
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = cpu_ms();
      const auto r = m.insert(f.pts, f.origin);
      cpu.push_back(cpu_ms() - c0);
      ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      free_updates += r.free_updates;
      occ_updates += r.occupied_updates;
      st_steps += r.see_through_steps;
      st_blocks += r.see_through_blocks;
    }
    benchmark::DoNotOptimize(m.tree().size());
  }
  state.counters["median_wall_ms"] = median(ms);
  state.counters["median_cpu_ms"] = median(cpu);
  state.counters["points_per_frame"] = double(frames[0].pts.size());
  state.counters["free_updates_per_frame"] = double(free_updates) / double(ms.size());
  state.counters["occ_updates_per_frame"] = double(occ_updates) / double(ms.size());
  if (see_through) {
    state.counters["see_through_voxel_steps_per_frame"] = double(st_steps) / double(ms.size());
    state.counters["see_through_blocks_per_frame"] = double(st_blocks) / double(ms.size());
  }
}

void BM_MapUpdateFast(benchmark::State& s) {
  run_update(s, false);
}
void BM_MapUpdatePlainInsertPointCloud(benchmark::State& s) {
  run_update(s, true);
}
void BM_MapUpdateFastAllRays(benchmark::State& s) {
  run_update(s, false, true);
}
void BM_MapUpdateFastSeeThrough(benchmark::State& s) {
  run_update(s, false, false, true);
}
BENCHMARK(BM_MapUpdateFastAllRays)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MapUpdateFast)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MapUpdateFastSeeThrough)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MapUpdatePlainInsertPointCloud)->Unit(benchmark::kMillisecond)->Iterations(1);

// finish() (inner nodes + prune) is run before each octomap publish / save, not per frame.
void BM_MapFinish(benchmark::State& state) {
  const auto& frames = frames30();
  for (auto _ : state) {
    state.PauseTiming();
    OccupancyMapper m;
    for (const auto& f : frames) m.insert(f.pts, f.origin);
    state.ResumeTiming();
    m.finish();
  }
}
BENCHMARK(BM_MapFinish)->Unit(benchmark::kMillisecond)->Iterations(3);

// Reference: ~1M voxels (a 50 x 50 m floor at 0.05 m, 2 layers); estimate: half of it, in an
// octree.
void BM_Completeness1M(benchmark::State& state) {
  std::vector<Eigen::Vector3f> ref;
  for (int i = 0; i < 1000; ++i)
    for (int j = 0; j < 500; ++j)
      for (int k = 0; k < 2; ++k)
        ref.emplace_back((float(i) + 0.5f) * 0.05f, (float(j) + 0.5f) * 0.05f,
                         (float(k) + 0.5f) * 0.05f);
  CompletenessEvaluator ev(VoxelSet::from_points(ref, 0.05));
  octomap::OcTree tree(0.05);
  for (std::size_t n = 0; n < ref.size(); n += 2)
    tree.updateNode(ref[n].x(), ref[n].y(), ref[n].z(), true, true);
  tree.updateInnerOccupancy();
  double c = 0;
  for (auto _ : state) c = ev.evaluate(tree).completeness;
  state.counters["reference_voxels"] = double(ev.reference().size());
  state.counters["completeness"] = c;
}
BENCHMARK(BM_Completeness1M)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_DetectorLab(benchmark::State& state) {
  OccupancyMapper m;
  for (const auto& f : frames30()) m.insert(f.pts, f.origin);
  const auto occ = m.occupied_centres(Eigen::Vector3f(-8, -8, -1), Eigen::Vector3f(8, 8, 2.5));
  GroundTargetDetector det;
  std::size_t n = 0;
  for (auto _ : state) n = det.detect(occ).detections.size();
  state.counters["voxels"] = double(occ.size());
  state.counters["detections"] = double(n);
}
BENCHMARK(BM_DetectorLab)->Unit(benchmark::kMillisecond)->Iterations(5);

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

// A real drive: the simulated sphere tours the tactical hall (trajectory_frames.hpp) for
// range(1) seconds at 10 Hz, every frame inserted as it comes (0.05 m, default config; range(0)
// = 1: plain OcTree::insertPointCloud on the same frames; 2: with see_through, 3: with its full
// rule). Steady state = after the first minute. Only insert() is timed (thread CPU time), not the
// simulator.
void BM_TrajectoryRun(benchmark::State& state) {
  const bool plain = state.range(0) == 1, see_through = state.range(0) >= 2,
             full_rule = state.range(0) == 3;
  const int frames = static_cast<int>(state.range(1)) * 10;  // range(1) [s] at 10 Hz
  std::vector<double> first, steady;
  std::vector<double> mb_at_minute;
  double points = 0, driven = 0, end_mb = 0, updates = 0, skips = 0, st_steps = 0, st_blocks = 0,
         st_voxels = 0, rebuilds = 0, stale = 0, stale_mb = 0;
  for (auto _ : state) {
    state.PauseTiming();
    peral::mapping::testing::TrajectoryFrames drive("tactical", 1);
    MapperConfig cfg;
    cfg.plain = plain;
    cfg.see_through = see_through;
    if (full_rule) cfg.see_through_after = -1.0;
    OccupancyMapper m(cfg);
    state.ResumeTiming();
    for (int i = 0; i < frames; ++i) {
      state.PauseTiming();
      const auto& f = drive.next();
      state.ResumeTiming();
      const double c0 = cpu_ms();
      const auto r = m.insert(f.pts, f.origin, f.t);
      (i < 600 ? first : steady).push_back(cpu_ms() - c0);
      rebuilds += r.see_through_rebuild ? 1 : 0;
      stale += double(r.see_through_stale);
      updates += double(r.occupied_updates + r.free_updates);
      skips += double(r.clamped_skips);
      st_steps += double(r.see_through_steps);
      st_blocks += double(r.see_through_blocks);
      st_voxels += double(r.seen_through);
      points += double(f.pts.size());
      if ((i + 1) % 600 == 0) mb_at_minute.push_back(double(m.memory_bytes()) / 1e6);
    }
    driven = drive.distance();
    end_mb = double(m.memory_bytes()) / 1e6;
    stale_mb = double(m.see_through_memory_bytes()) / 1e6;
  }
  auto& v = steady.empty() ? first : steady;
  state.counters["median_cpu_ms"] = median(v);
  state.counters["p99_cpu_ms"] = percentile(v, 0.99);
  state.counters["max_cpu_ms"] = percentile(v, 1.0);
  state.counters["first_minute_median_cpu_ms"] = median(first);
  state.counters["points_per_frame"] = points / frames;
  state.counters["voxel_updates_per_frame"] = updates / frames;  // distinct voxels hit or carved
  state.counters["clamped_fraction"] =
      updates > 0 ? skips / updates : 0;  // of those, already clamped
  state.counters["driven_m"] = driven;
  if (see_through) {
    state.counters["see_through_voxel_steps_per_frame"] = st_steps / frames;
    state.counters["see_through_blocks_per_frame"] = st_blocks / frames;
    state.counters["seen_through_per_frame"] = st_voxels / frames;  // voxels cleared
    state.counters["bound_rebuilds_per_frame"] = rebuilds / frames;
    state.counters["stale_voxels_per_frame"] = stale / frames;  // candidates (see_through_after)
    state.counters["stale_bookkeeping_MB_end"] = stale_mb;
  }
  state.counters["octree_MB_1min"] = mb_at_minute.empty() ? 0 : mb_at_minute.front();
  state.counters["octree_MB_end"] = end_mb;
  if (mb_at_minute.size() >= 6)  // growth over the last 5 minutes
    state.counters["octree_MB_per_min_last5"] =
        (mb_at_minute.back() - mb_at_minute[mb_at_minute.size() - 6]) / 5;
}
// /0/600: the 10-minute run (/0/120: its first 2 minutes, steady = the second). /0/6 vs /1/6: fast
// path vs insertPointCloud on the same first 6 s (insertPointCloud takes ~2 s per frame at 0.05 m
// and 12 m range). /2/60: with see_through (its first minute; /2/120: steady = the second);
// /3/120: see_through with the full rule (see_through_after < 0: every occupied voxel).
BENCHMARK(BM_TrajectoryRun)
    ->Args({0, 600})
    ->Args({0, 120})
    ->Args({0, 6})
    ->Args({1, 6})
    ->Args({2, 60})
    ->Args({2, 120})
    ->Args({3, 120})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
