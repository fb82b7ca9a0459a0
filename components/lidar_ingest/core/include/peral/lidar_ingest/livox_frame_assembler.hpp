#pragma once
// Groups Livox point packets into fixed-period frames (the Mid-360 scans non-repetitively, so a
// "frame" is just an integration window). Frame boundaries are multiples of the period in
// sensor time, so consecutive frames tile time without gaps or overlap.
//
// Outside bytes cannot stall or bloat it: a frame holds at most `max_points` (the rest of its
// window is dropped, counted), an open frame is emitted once it has been open `max_open` host
// seconds past its window, and the sensor timeline may restart. A packet whose time is more than
// `max_jump` away from the last one is held back: if the next packet agrees with the old timeline
// it was an outlier (dropped, counted); if it agrees with the held one, the sensor clock really
// jumped (reset, or a PTP/GPS step) and framing resumes on the new timeline. A `time_type` change
// (power-on / PTP / GPS) restarts the timeline at once. Each timeline is an epoch; frames carry it
// so that the driver maps each to host time with the offset of its own epoch.
#include <cstdint>
#include <optional>
#include <vector>

#include "peral/lidar_ingest/cloud_filter.hpp"
#include "peral/lidar_ingest/livox_packet.hpp"
#include "peral/lidar_ingest/packet_sequence.hpp"

namespace peral::lidar_ingest {

struct AssemblerConfig {
  double period{0.1};  ///< [s] frame window, sensor time
  std::size_t max_points{
      500000};  ///< per frame (25x a 10 Hz Mid-360 frame); beyond: dropped, counted
  double max_open{
      1.0};  ///< [s] host time an open frame may outlive its window before it is emitted
  double max_jump{1.0};  ///< [s] sensor-time step between packets that makes the clock suspect
};

struct AssembledFrame {
  std::uint64_t stamp_ns{0};     ///< [ns] sensor time of the window start (t = 0)
  std::uint64_t epoch{0};        ///< sensor timeline the stamp belongs to
  std::vector<RawPoint> points;  ///< t relative to stamp_ns [s]
};

struct AssemblerStats {
  std::uint64_t packets{0}, points{0}, late_points{0}, overflow_points{0}, frames{0},
      stale_frames{0};
  std::uint64_t clock_jumps{0}, outlier_packets{0}, time_type_changes{0};
  SequenceStats sequence;  ///< lost / reordered / duplicate / restarted udp_cnt
};

class LivoxFrameAssembler {
 public:
  explicit LivoxFrameAssembler(AssemblerConfig cfg = {});
  explicit LivoxFrameAssembler(double period_s) : LivoxFrameAssembler(AssemblerConfig{period_s}) {}
  /// Add a parsed point packet received at host time `host_ns`; returns the frames it completes.
  std::vector<AssembledFrame> add(const LivoxPacket& p, std::int64_t host_ns = 0);
  /// Another sender took the stream over (source_lock.hpp): its udp_cnt starts afresh.
  void new_sender() { seq_.restart(); }
  /// Emit the open frame when it has outlived its window by max_open at host time `host_ns`.
  std::optional<AssembledFrame> tick(std::int64_t host_ns);
  /// Emit the partial frame (on shutdown).
  std::optional<AssembledFrame> flush();
  const AssemblerStats& stats() const {
    st_.sequence = seq_.stats();
    return st_;
  }
  /// Current timeline; starts at 0, +1 at every clock jump or time_type change.
  std::uint64_t epoch() const { return epoch_; }

 private:
  void restart(std::vector<AssembledFrame>& done);
  void insert(const std::vector<LivoxPoint>& pts, std::int64_t host_ns,
              std::vector<AssembledFrame>& done);
  void close(std::vector<AssembledFrame>& done);
  bool far(std::uint64_t a, std::uint64_t b) const {
    return (a > b ? a - b : b - a) > max_jump_ns_;
  }

  AssemblerConfig cfg_;
  std::uint64_t period_ns_, max_jump_ns_, max_open_ns_;
  bool started_{false};
  std::uint64_t window_{0};  ///< start of the current window [ns]
  std::uint64_t last_t_{0};  ///< first-point time of the last accepted packet [ns]
  std::uint8_t time_type_{0};
  std::uint64_t epoch_{0};
  std::int64_t opened_host_{0};  ///< [ns] host time the current window got its first point
  struct Held {
    std::uint64_t t;
    std::int64_t host_ns;
    std::vector<LivoxPoint> points;
  };
  std::optional<Held> held_;  ///< packet far off the timeline, awaiting confirmation
  PacketSequence seq_;
  AssembledFrame cur_;
  mutable AssemblerStats st_;
};

}  // namespace peral::lidar_ingest
