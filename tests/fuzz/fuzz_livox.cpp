// libFuzzer: Livox Mid-360 datagrams through the packet parser and the frame assembler. The input
// is a sequence of records [u16 length][u16 host-time step in 0.1 ms][bytes]; CRC checking is off
// so the fuzzer reaches the fields behind it (and on, once, for the CRC path). Checks the
// assembler's bounds: frames never exceed max_points and every point lies inside its window.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "peral/lidar_ingest/livox_frame_assembler.hpp"
#include "peral/lidar_ingest/livox_packet.hpp"

using namespace peral::lidar_ingest;

namespace {
void check(const AssembledFrame& f, const AssemblerConfig& cfg) {
  if (f.points.size() > cfg.max_points) std::abort();
  for (const auto& p : f.points)
    if (!(p.t >= 0.0f && p.t <= static_cast<float>(cfg.period) * 1.0001f)) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  AssemblerConfig cfg;
  cfg.max_points = 2000;
  LivoxFrameAssembler a(cfg);
  std::int64_t host = 0;
  std::size_t pos = 0;
  while (size - pos >= 4) {
    std::uint16_t len, step;
    std::memcpy(&len, data + pos, 2);
    std::memcpy(&step, data + pos + 2, 2);
    pos += 4;
    len = static_cast<std::uint16_t>(len < size - pos ? len : size - pos);
    const LivoxPacket p = livox::parse(data + pos, len, false);
    (void)livox::parse(data + pos, len, true);
    pos += len;
    host += static_cast<std::int64_t>(step) * 100'000;
    if (!p.ok) continue;
    for (const auto& f : a.add(p, host)) check(f, cfg);
    if (auto f = a.tick(host)) check(*f, cfg);
  }
  if (auto f = a.flush()) check(*f, cfg);
  const auto& s = a.stats();
  if (s.sequence.lost > s.packets * 65536ULL) std::abort();  // no wrapped (negative) count
  return 0;
}
