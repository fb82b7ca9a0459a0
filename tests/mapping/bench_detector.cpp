// Detector benchmarks: the cost of one detector pass (the component runs one per second) on
// maps built from synthetic scans: the lab (a 16 x 16 m box around the robot, the component's
// default detect_radius of 8 m) and the look-alike room, with the body-evidence test and
// without it (the bounding-box test alone, as before issue 15); and the tracker's map check of
// a confirmed target's voxels. CPU time of this thread, median of the iterations.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <memory>

#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/occupancy_mapper.hpp"
#include "peral/mapping/target_tracker.hpp"
#include "synthetic_scene.hpp"
#include "map_query.hpp"

using namespace peral::mapping;
using peral::mapping::testing::rot_zy;
using peral::mapping::testing::Scene;

using peral::mapping::testing::query_of;

namespace {

double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

/// Map of `scene` from views on a 2.2 m ring around each of `centres`, 2 x 20k rays per view.
std::unique_ptr<OccupancyMapper> map_of(const Scene& scene,
                                        const std::vector<Eigen::Vector2d>& centres) {
  auto m = std::make_unique<OccupancyMapper>();
  std::mt19937 rng(1);
  for (const auto& c : centres)
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d v(c.x() + 2.2 * std::cos(i * M_PI / 2 + 0.3),
                              c.y() + 2.2 * std::sin(i * M_PI / 2 + 0.3), 0.3);
      for (int k = 0; k < 2; ++k)
        m->insert(scene.scan(v, 20000, rng, -7, 52, 0.02), v.cast<float>());
    }
  return m;
}

const OccupancyMapper& lab_map() {
  static const auto m = [] {
    Scene s;
    s.lab();
    return map_of(s, {{-3.5, 1.5}, {0, 1.5}, {3.5, 1.5}, {-3, -2}, {1.5, -2}, {4, -2}});
  }();
  return *m;
}

const OccupancyMapper& lookalike_map() {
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

/// One pass as the component runs it: occupied centres in the box, then detect().
void run_pass(benchmark::State& state, const OccupancyMapper& m, bool shape) {
  DetectorConfig cfg;
  cfg.shape_test = shape;
  const GroundTargetDetector det(cfg);
  const auto q = query_of(m);
  std::vector<double> ms;
  std::size_t n = 0, voxels = 0;
  for (auto _ : state) {
    const double c0 = cpu_ms();
    const auto occ = m.occupied_centres(Eigen::Vector3f(-8, -8, -1), Eigen::Vector3f(8, 8, 2.5));
    const auto r = det.detect(occ, q);
    ms.push_back(cpu_ms() - c0);
    n = r.detections.size();
    voxels = occ.size();
  }
  state.counters["median_cpu_ms"] = median(ms);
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

// The tracker's support check of one confirmed, unmatched target (~1000 voxel look-ups).
void BM_TrackerSupportCheck(benchmark::State& state) {
  const auto& m = lookalike_map();
  const auto q = query_of(m);
  const auto r = GroundTargetDetector().detect(m.occupied_centres(), q);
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
