// What PERAL's MCAP writer sustains (the ceiling of `peral record`): messages of one size, 1 MB
// chunks, to a file in the temp directory (the page cache: the recorder does not fsync either).
// Sizes: odom (700 B), a 64 kB sample, a LiDAR frame (lidar/raw, 409600 B). Iterations are fixed
// so the file stays below ~200 MB.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "peral/recording/mcap_writer.hpp"

namespace {

void BM_McapWrite(benchmark::State& st) {
  const auto size = static_cast<std::size_t>(st.range(0));
  const std::vector<std::uint8_t> payload(size, 0x5a);
  const auto path = std::filesystem::temp_directory_path() /
                    ("peral_bench_mcap_" + std::to_string(::getpid()) + ".mcap");
  peral::recording::McapWriter w;
  std::string err;
  if (!w.open(path.string(), {}, &err)) {
    st.SkipWithError(err.c_str());
    return;
  }
  const auto schema = w.add_schema("sensor_msgs/msg/PointCloud2", "ros2msg", "");
  const auto channel = w.add_channel(schema, "/lidar/raw", "cdr");
  std::uint64_t t = 0;
  std::uint32_t seq = 0;
  for (auto _ : st) {
    w.write(channel, seq++, t, t, payload.data(), size);
    t += 100'000'000;
  }
  if (!w.close()) st.SkipWithError(w.error().c_str());
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations() * size));
  st.counters["file_MB"] = 1e-6 * static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_McapWrite)
    ->Arg(700)
    ->Iterations(200000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_McapWrite)
    ->Arg(65536)
    ->Iterations(3000)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_McapWrite)
    ->Arg(409600)
    ->Iterations(500)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
