// The sim plugin in the lockstep host (harness, DDS off): realtime factor for the lab world,
// including message construction and delivery. Arg 0: drive as built (latencies: 1 kHz tick);
// arg 1: ideal_drive (200 Hz tick), the cost of the real-robot effects.
#include <benchmark/benchmark.h>

#include <ctime>

#include "harness.hpp"

static void BM_SimComponentLabLockstep(benchmark::State& st) {
  peral::testing::Harness h;
  h.add("sim", "sim", st.range(0) ? "world: lab\nideal_drive: true\n" : "world: lab\n");
  auto& clouds = h.record<sensor_msgs::msg::PointCloud2>("lidar/raw", peral::Qos::sensor());
  h.start();
  peral::msg::WheelCommand cmd;
  cmd.left(10.0);
  cmd.right(12.0);
  h.inject("drive/wheels", cmd);
  const std::clock_t c0 = std::clock();  // process CPU time, all threads (the host may use several)
  for (auto _ : st) {
    h.run_for(1.0);
    clouds.clear();
  }
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  st.counters["sim_s_per_s"] =
      benchmark::Counter(double(st.iterations()), benchmark::Counter::kIsRate);
  st.counters["sim_s_per_process_cpu_s"] = double(st.iterations()) / cpu;
}
BENCHMARK(BM_SimComponentLabLockstep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
