// Odometry benchmarks on simulator recordings (~20k-point MID360 frames): per-frame cost with
// its breakdown, scaling with points per frame, map memory after 10 minutes of lab driving.
// Counters are medians over frames of the core's own per-stage timers [ms].
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>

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

// The paper experiment's figure-8 in the tactical world (30 s): a larger map, more matches.
void BM_LioFrameTactical(benchmark::State& state) {
  run_frames(state, cached_recording("tactical_fig8"));
}
BENCHMARK(BM_LioFrameTactical)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_LioFrameScaling(benchmark::State& state) {
  run_frames(state, recording_with(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_LioFrameScaling)
    ->Arg(5000)
    ->Arg(20000)
    ->Arg(80000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The map search alone, on what the odometry searches: the map after 30 s of driving (built by
// the filter itself) queried with the downsampled, registered points of the next 5 s; lab and
// tactical (tactical_fig8: 20 s of map, the next 5 s of queries).
// Counters nn_points / d2_sum are a checksum of the results (equal before / after a rewrite).
struct KnnCase {
  VoxelMap map;
  std::vector<Eigen::Vector3f> queries;
  std::vector<std::vector<Eigen::Vector3f>> bodies;  ///< deskewed frames (body), for downsampling
};
KnnCase make_knn_case(const SimRun& rec, std::size_t map_frame) {
  {
    LioConfig cfg;
    cfg.initial_lidar_pose = rec.initial_lidar;
    LidarInertialOdometry lio(cfg);
    std::optional<VoxelMap> map;
    std::vector<Eigen::Vector3f> queries;
    std::vector<std::vector<Eigen::Vector3f>> bodies;
    VoxelDownsample down(cfg.downsample);
    std::vector<std::uint32_t> keep;
    std::size_t i = 0, frame = 0;
    for (const auto& f : rec.frames) {
      float t_max = 0;
      for (const auto& p : f.points) t_max = std::max(t_max, p.t);
      while (i < rec.imu.size() && rec.imu[i].t <= f.stamp + t_max + 0.006)
        lio.add_imu(rec.imu[i++]);
      const FrameResult r = lio.add_frame(f);
      if (++frame == map_frame) map = lio.map();
      if (frame <= map_frame || r.registered.empty()) continue;
      down.apply(r.registered, keep);
      for (auto k : keep) queries.push_back(r.registered[k]);
      const Eigen::Matrix3f Rt = r.state.R.transpose().cast<float>();
      const Eigen::Vector3f p = r.state.p.cast<float>();
      std::vector<Eigen::Vector3f> body(r.registered.size());
      for (std::size_t k = 0; k < body.size(); ++k) body[k] = Rt * (r.registered[k] - p);
      bodies.push_back(std::move(body));
      if (frame == map_frame + 50) break;
    }
    return KnnCase{std::move(*map), std::move(queries), std::move(bodies)};
  }
}
/// 0: lab (lab_fig8_exc_on), 1: tactical (tactical_fig8).
const KnnCase& knn_case(std::int64_t world) {
  static const KnnCase lab = make_knn_case(recording_with(20000), 300);
  if (world == 0) return lab;
  static const KnnCase tactical = make_knn_case(cached_recording("tactical_fig8"), 200);
  return tactical;
}

void BM_VoxelMapKnn(benchmark::State& state) {
  const KnnCase& c = knn_case(state.range(0));
  VoxelMap::Knn nn;
  double n_sum = 0;
  std::uint64_t hash = 0;
  for (auto _ : state) {
    n_sum = 0, hash = 1469598103934665603ULL;  // FNV-1a over the bits of every result
    for (const auto& q : c.queries) {
      c.map.knn(q, 5, 1.0f, nn);
      n_sum += nn.n;
      for (int j = 0; j < nn.n; ++j) {
        const auto r = static_cast<std::size_t>(j);
        const float v[4] = {nn.d2[r], nn.pts[r].x(), nn.pts[r].y(), nn.pts[r].z()};
        std::uint32_t bits[4];
        std::memcpy(bits, v, sizeof bits);
        for (auto b : bits) hash = (hash ^ b) * 1099511628211ULL;
      }
    }
  }
  static bool printed[2] = {false, false};
  if (!printed[state.range(0)])
    std::printf("knn result hash (%s) %016llx\n", state.range(0) ? "tactical" : "lab",
                static_cast<unsigned long long>(hash));
  printed[state.range(0)] = true;
  state.counters["queries"] = static_cast<double>(c.queries.size());
  state.counters["s_per_query"] = benchmark::Counter(
      static_cast<double>(c.queries.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["nn_points"] = n_sum;
  state.counters["map_voxels"] = static_cast<double>(c.map.num_voxels());
}
BENCHMARK(BM_VoxelMapKnn)->ArgName("tactical")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Downsampling of a 20k-point deskewed frame (0.4 m voxels), as the filter does every frame.
void BM_VoxelDownsample20k(benchmark::State& state) {
  const KnnCase& c = knn_case(state.range(0));
  const bool cold = state.range(1) != 0;
  std::vector<unsigned char> other(16 << 20);  // what the rest of the stack touches in between
  VoxelDownsample down(0.4);
  std::vector<std::uint32_t> keep;
  double kept = 0;
  for (auto _ : state) {
    kept = 0;
    for (const auto& b : c.bodies) {
      if (cold) {  // caches as in the stack: the mapping ran since the last frame (not timed)
        state.PauseTiming();
        for (std::size_t i = 0; i < other.size(); i += 64) ++other[i];
        state.ResumeTiming();
      }
      down.apply(b, keep);
      kept += static_cast<double>(keep.size());
    }
  }
  benchmark::DoNotOptimize(other.data());
  state.counters["s_per_frame"] = benchmark::Counter(
      static_cast<double>(c.bodies.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["kept"] = kept;
}
BENCHMARK(BM_VoxelDownsample20k)
    ->ArgNames({"tactical", "cold"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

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
