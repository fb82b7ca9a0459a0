// Detector benchmarks: the cost of one detector pass (the component runs one per second) on
// maps built from synthetic scans: the lab (a 16 x 16 m box around the robot, the component's
// default detect_radius of 8 m) and the look-alike room, with the body-evidence test and
// without it (the bounding-box test alone, as before issue 15); the tracker's map check of a
// confirmed target's voxels; and the per-frame cost of keeping the returns' heights
// (ReturnHeights) for the detector. CPU time of this thread, median of the iterations.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <memory>
#include <set>

#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/return_heights.hpp"
#include "peral/mapping/target_tracker.hpp"
#include "synthetic_scene.hpp"
#include "trajectory_frames.hpp"
#include "map_query.hpp"

using namespace peral::mapping;
using peral::mapping::testing::Drive;
using peral::mapping::testing::rot_zy;
using peral::mapping::testing::Scene;
using peral::mapping::testing::TrajectoryFrames;

using peral::mapping::testing::query_of;

namespace {

double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

/// A map and the returns' heights, as the mapping component keeps them.
struct Mapped {
  OccupancyMapper m;
  ReturnHeights h;
};

/// Map of `scene` from views on a 2.2 m ring around each of `centres`, 2 x 20k rays per view.
std::unique_ptr<Mapped> map_of(const Scene& scene, const std::vector<Eigen::Vector2d>& centres) {
  auto m = std::make_unique<Mapped>();
  std::mt19937 rng(1);
  for (const auto& c : centres)
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d v(c.x() + 2.2 * std::cos(i * M_PI / 2 + 0.3),
                              c.y() + 2.2 * std::sin(i * M_PI / 2 + 0.3), 0.3);
      for (int k = 0; k < 2; ++k) {
        const auto pts = scene.scan(v, 20000, rng, -7, 52, 0.02);
        m->m.insert(pts, v.cast<float>());
        m->h.add(pts, v.cast<float>());
      }
    }
  return m;
}

const Mapped& lab_map() {
  static const auto m = [] {
    Scene s;
    s.lab();
    return map_of(s, {{-3.5, 1.5}, {0, 1.5}, {3.5, 1.5}, {-3, -2}, {1.5, -2}, {4, -2}});
  }();
  return *m;
}

const Mapped& lookalike_map() {
  static const auto m = [] {
    Scene s;
    s.room(12, 12, 2.5);
    s.box({-3.0, -3.0, 0.125}, {1.7, 0.4, 0.25}, rot_zy(0.3, 0));
    s.box({3.0, 3.0, 0.075}, {1.8, 0.6, 0.15}, rot_zy(-0.2, 0));
    s.box({3.4, 1.6, 0.09}, {0.6, 0.6, 0.18}, rot_zy(0.4, 0));
    s.dummy({0.3, 0.4, 0.0}, 2.3);
    return map_of(s, {{-3, -3}, {-3, 3}, {3, -3}, {3, 3}, {0, 0}});
  }();
  return *m;
}

/// One pass as the component runs it: occupied centres in the box, then detect() (with the
/// returns' heights; the box test alone without).
void run_pass(benchmark::State& state, const Mapped& mp, bool shape) {
  DetectorConfig cfg;
  cfg.shape_test = shape;
  const GroundTargetDetector det(cfg);
  const auto& m = mp.m;
  const auto q = query_of(m);
  std::vector<double> ms, detect_ms;
  std::size_t n = 0, voxels = 0;
  for (auto _ : state) {
    const double c0 = cpu_ms();
    const auto occ = m.occupied_centres(Eigen::Vector3f(-8, -8, -1), Eigen::Vector3f(8, 8, 2.5));
    const double c1 = cpu_ms();
    const auto r = det.detect(occ, q, shape ? &mp.h : nullptr);
    ms.push_back(cpu_ms() - c0);
    detect_ms.push_back(cpu_ms() - c1);
    n = r.detections.size();
    voxels = occ.size();
  }
  state.counters["median_cpu_ms"] = median(ms);
  state.counters["detect_cpu_ms"] = median(detect_ms);  // detect() alone, without the box query
  state.counters["voxels"] = double(voxels);
  state.counters["detections"] = double(n);
}

void BM_DetectorPassLab(benchmark::State& s) {
  run_pass(s, lab_map(), true);
}
void BM_DetectorPassLabBoxTestOnly(benchmark::State& s) {
  run_pass(s, lab_map(), false);
}
void BM_DetectorPassLookalikes(benchmark::State& s) {
  run_pass(s, lookalike_map(), true);
}
void BM_DetectorPassLookalikesBoxTestOnly(benchmark::State& s) {
  run_pass(s, lookalike_map(), false);
}
BENCHMARK(BM_DetectorPassLab)->Unit(benchmark::kMillisecond)->Iterations(7);
BENCHMARK(BM_DetectorPassLabBoxTestOnly)->Unit(benchmark::kMillisecond)->Iterations(7);
BENCHMARK(BM_DetectorPassLookalikes)->Unit(benchmark::kMillisecond)->Iterations(7);
BENCHMARK(BM_DetectorPassLookalikesBoxTestOnly)->Unit(benchmark::kMillisecond)->Iterations(7);

// What the mapping component adds per frame for the detector: one 20k-point frame of the lab
// into ReturnHeights (the highest / mean return height per voxel), on a warm store.
void BM_ReturnHeightsAddFrame(benchmark::State& state) {
  Scene s;
  s.lab();
  std::mt19937 rng(2);
  const Eigen::Vector3d v(0.0, 0.0, 0.3);
  const auto frame = s.scan(v, 20000, rng, -7, 52, 0.02);
  ReturnHeights h;
  h.add(frame, v.cast<float>());
  std::vector<double> ms;
  for (auto _ : state) {
    const double c0 = cpu_ms();
    h.add(frame, v.cast<float>());
    ms.push_back(cpu_ms() - c0);
  }
  state.counters["median_cpu_ms"] = median(ms);
  state.counters["points"] = double(frame.size());
  state.counters["voxels"] = double(h.voxels());
}
BENCHMARK(BM_ReturnHeightsAddFrame)->Unit(benchmark::kMicrosecond)->Iterations(20);

// The same frame into a store that already holds ~600k voxels (a long run's table, ~48 MB: its
// lookups miss the cache, as in the component after a minute of driving).
void BM_ReturnHeightsAddFrameLargeStore(benchmark::State& state) {
  Scene s;
  s.lab();
  std::mt19937 rng(2);
  const Eigen::Vector3d v(0.0, 0.0, 0.3);
  const auto frame = s.scan(v, 20000, rng, -7, 52, 0.02);
  ReturnHeights h;
  std::uniform_real_distribution<float> xy(-8.f, 8.f), z(-0.9f, 2.4f);
  std::vector<Eigen::Vector3f> fill(600000);
  for (auto& p : fill) p = {xy(rng), xy(rng), z(rng)};
  h.add(fill, v.cast<float>());
  h.add(frame, v.cast<float>());
  std::vector<double> ms;
  for (auto _ : state) {
    const double c0 = cpu_ms();
    h.add(frame, v.cast<float>());
    ms.push_back(cpu_ms() - c0);
  }
  state.counters["median_cpu_ms"] = median(ms);
  state.counters["points"] = double(frame.size());
  state.counters["voxels"] = double(h.voxels());
}
BENCHMARK(BM_ReturnHeightsAddFrameLargeStore)->Unit(benchmark::kMicrosecond)->Iterations(20);

// How much of the map a pass could skip if it ran only where the map changed since the last
// pass (issue 12's dirty regions): the sphere drives the ground_target loop through the touching
// world (test_detector_sim.cpp's drive, true poses) and, once per simulated second, the 0.2 m
// ground cells of the near-ground band (occupied voxels 0.05-0.7 m up, a flat floor) that lie
// within one cell of an occupancy flip since the previous pass are counted ("dirty": a cluster
// there may have changed; one cell of margin because clustering bridges 0.11 m and the width
// cue looks 0.15 m beside an object). Counter: median share over the passes from 5 s on.
void BM_DetectorDirtyShareWhileDriving(benchmark::State& state) {
  std::vector<double> share;
  for (auto _ : state) {
    Drive d;
    d.world = "touching";
    d.start = {0.0, -1.3, 0.0};
    d.waypoints = peral::mapping::testing::circle({0.0, 0.0}, 1.3, 16);
    d.speed = 0.4;
    TrajectoryFrames frames(d);
    OccupancyMapper m;
    std::uint64_t cursor = 0;
    double next = 1.0;
    auto cell = [](double x, double y) {
      return std::pair{int(std::floor(x / 0.2)), int(std::floor(y / 0.2))};
    };
    for (;;) {
      const auto& f = frames.next();
      if (f.t > 24.0) break;
      m.insert(f.pts, f.origin);
      if (f.t < next) continue;
      next += 1.0;
      const auto batch = m.changes_since(cursor);
      cursor = batch.next;
      if (f.t < 5.0) continue;
      std::set<std::pair<int, int>> dirty, band;
      for (const auto& c : batch.changes) {
        const auto p = m.tree().keyToCoord(c.key);
        if (p.z() < 0.05 || p.z() > 0.7) continue;
        const auto [ix, iy] = cell(p.x(), p.y());
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy) dirty.insert({ix + dx, iy + dy});
      }
      for (const auto& p : m.occupied_centres())
        if (p.z() >= 0.05f && p.z() <= 0.7f) band.insert(cell(p.x(), p.y()));
      std::size_t n = 0;
      for (const auto& c : band) n += dirty.count(c);
      share.push_back(band.empty() ? 0.0 : double(n) / double(band.size()));
    }
  }
  state.counters["dirty_band_share_median"] = median(share);
  state.counters["passes"] = double(share.size());
}
BENCHMARK(BM_DetectorDirtyShareWhileDriving)->Unit(benchmark::kSecond)->Iterations(1);

// The tracker's support check of one confirmed, unmatched target (~1000 voxel look-ups).
void BM_TrackerSupportCheck(benchmark::State& state) {
  const auto& m = lookalike_map().m;
  const auto q = query_of(m);
  const auto r = GroundTargetDetector().detect(m.occupied_centres(), q, &lookalike_map().h);
  if (r.detections.empty()) {
    state.SkipWithError("no detection to track");
    return;
  }
  std::vector<double> ms;
  for (auto _ : state) {
    state.PauseTiming();
    TargetTracker tr;
    for (int i = 0; i < 3; ++i) tr.update(r.detections, i, q);
    state.ResumeTiming();
    const double c0 = cpu_ms();
    tr.update({}, 3, q);
    ms.push_back(cpu_ms() - c0);
  }
  state.counters["median_cpu_ms"] = median(ms);
  state.counters["voxels"] = double(r.detections[0].cells.size());
}
BENCHMARK(BM_TrackerSupportCheck)->Unit(benchmark::kMicrosecond)->Iterations(20);

}  // namespace

BENCHMARK_MAIN();
