#pragma once
// Groups Livox point packets into fixed-period frames (the Mid-360 scans non-repetitively, so a
// "frame" is just an integration window). Frame boundaries are multiples of the period in
// sensor time, so consecutive frames tile time without gaps or overlap.
#include <cstdint>
#include <optional>
#include <vector>

#include "peral/lidar_ingest/cloud_filter.hpp"
#include "peral/lidar_ingest/livox_packet.hpp"

namespace peral::ingest {

struct AssembledFrame {
  std::uint64_t stamp_ns{0};      ///< [ns] sensor time of the window start (t = 0)
  std::vector<RawPoint> points;   ///< t relative to stamp_ns [s]
};

struct AssemblerStats {
  std::uint64_t packets{0}, points{0}, late_points{0}, lost_packets{0}, frames{0};
};

class LivoxFrameAssembler {
 public:
  explicit LivoxFrameAssembler(double period_s = 0.1) : period_ns_(static_cast<std::uint64_t>(period_s * 1e9)) {}
  /// Add a parsed point packet; returns the frames completed by it (usually 0 or 1).
  std::vector<AssembledFrame> add(const LivoxPacket& p);
  /// Emit the partial frame (on shutdown).
  std::optional<AssembledFrame> flush();
  const AssemblerStats& stats() const { return st_; }

 private:
  std::uint64_t period_ns_;
  bool started_{false};
  std::uint64_t window_{0};  ///< start of the current window [ns]
  std::optional<std::uint16_t> last_udp_cnt_;
  AssembledFrame cur_;
  AssemblerStats st_;
};

}  // namespace peral::ingest
