// Odometry benchmarks on simulator recordings (~20k-point MID360 frames): per-frame cost with
// its breakdown, scaling with points per frame, map memory after 10 minutes of lab driving.
// Counters are medians over frames of the core's own per-stage timers [ms].
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>

#include "lio_replay.hpp"
#include "sim_recordings.hpp"

using namespace peral::odometry;
using namespace peral::odometry::test;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

const SimRun& recording_with(int points_per_frame) {
  static std::map<int, SimRun> cache;
  auto it = cache.find(points_per_frame);
  if (it != cache.end()) return it->second;
  if (points_per_frame == 20000) return cache[20000] = cached_recording("lab_fig8_exc_on");
  Scenario s = scenario("lab_fig8_exc_on");
  s.duration = 15;
  s.lidar_points_per_second = points_per_frame * 10;
  return cache[points_per_frame] = simulate(s, 1);
}

// One benchmark iteration = one whole replay; per-frame statistics go into counters.
void run_frames(benchmark::State& state, const SimRun& rec) {
  std::vector<double> total, deskew, down, search, update, pts, used;
  ReplayScore sc;
  for (auto _ : state) {
    total.clear(), deskew.clear(), down.clear(), search.clear(), update.clear(), pts.clear(),
        used.clear();
    sc = replay(rec, LioConfig{}, {0, 0, -0.047}, [&](const FrameResult& r) {
      if (r.status != FrameResult::Status::Ok) return;
      total.push_back(r.ms_total), deskew.push_back(r.ms_deskew), down.push_back(r.ms_downsample);
      search.push_back(r.ms_search), update.push_back(r.ms_update);
      pts.push_back(r.points_in), used.push_back(r.points_used);
    });
  }
  state.counters["frame_ms_median"] = median(total);
  std::vector<double> sorted = total;
  std::sort(sorted.begin(), sorted.end());
  state.counters["frame_ms_p95"] = sorted.empty() ? 0 : sorted[sorted.size() * 95 / 100];
  state.counters["deskew_ms"] = median(deskew);
  state.counters["downsample_ms"] = median(down);
  state.counters["search_ms"] = median(search);
  state.counters["update_ms"] = median(update);
  state.counters["points_per_frame"] = median(pts);
  state.counters["points_used"] = median(used);
  state.counters["ate_mm"] = sc.ate_rmse * 1000;
}

void BM_LioFrameLab20k(benchmark::State& state) {
  run_frames(state, recording_with(20000));
}
BENCHMARK(BM_LioFrameLab20k)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_LioFrameScaling(benchmark::State& state) {
  run_frames(state, recording_with(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_LioFrameScaling)
    ->Arg(5000)
    ->Arg(20000)
    ->Arg(80000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Ten minutes of figure-8 driving in the lab, streamed from the simulator into the filter.
void BM_MapMemoryLab10min(benchmark::State& state) {
  for (auto _ : state) {
    const Scenario s = scenario("lab_10min");
    LioConfig cfg;
    std::unique_ptr<LidarInertialOdometry> lio;
    std::vector<ImuSample> imu;
    std::size_t peak = 0;
    std::vector<double> total;
    simulate(s, 1, false, [&](const SimRun& chunk) {
      if (!lio) {
        cfg.initial_lidar_pose =
            chunk.truth.empty() ? Eigen::Isometry3d::Identity() : chunk.truth.front().lidar;
        lio = std::make_unique<LidarInertialOdometry>(cfg);
      }
      imu.insert(imu.end(), chunk.imu.begin(), chunk.imu.end());
      for (const auto& f : chunk.frames) {
        float t_max = 0;
        for (const auto& p : f.points) t_max = std::max(t_max, p.t);
        std::size_t k = 0;
        while (k < imu.size() && imu[k].t <= f.stamp + t_max + 0.006) lio->add_imu(imu[k++]);
        imu.erase(imu.begin(), imu.begin() + static_cast<long>(k));
        const FrameResult r = lio->add_frame(f);
        if (r.status == FrameResult::Status::Ok) total.push_back(r.ms_total);
        peak = std::max(peak, lio->map().memory_bytes());
      }
    });
    state.counters["map_MB"] = static_cast<double>(lio->map().memory_bytes()) / 1e6;
    state.counters["map_peak_MB"] = static_cast<double>(peak) / 1e6;
    state.counters["map_voxels"] = static_cast<double>(lio->map().num_voxels());
    state.counters["map_points"] = static_cast<double>(lio->map().num_points());
    state.counters["frame_ms_median"] = median(total);
  }
}
BENCHMARK(BM_MapMemoryLab10min)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
