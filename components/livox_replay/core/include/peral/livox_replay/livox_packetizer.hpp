#pragma once
// Frames and IMU samples -> protocol-correct Livox SDK2 (Mid-360) UDP packets, as the sensor
// itself would send them: one packet per `points_per_packet` consecutive laser shots at the
// sensor's fixed shot rate, no-return shots included as zero points (the real sensor sends them,
// which is what keeps per-point times implicit: sample i of a packet is at timestamp +
// i·time_interval/(dot_num−1)), a udp_cnt that counts every packet sent, IMU packets of one
// sample. Faults a real link or sensor has can be injected: packet loss, reordering of adjacent
// packets, a sensor clock jump. Deterministic for a given seed.
#include <cstdint>
#include <random>
#include <vector>

#include "peral/lidar_ingest/cloud_filter.hpp"  // RawPoint: x, y, z, intensity, t (DDS-free)

namespace peral::livox_replay {

struct PacketizerConfig {
  double points_per_second{200000.0};  ///< [1/s] shot rate (Mid-360 datasheet: 200,000 points/s)
  int points_per_packet{96};           ///< dot_num of a cartesian packet (Mid-360 protocol: 96)
  double loss{0.0};     ///< probability a packet is dropped (its udp_cnt is still used)
  double reorder{0.0};  ///< probability a packet is swapped with the next one
  std::uint64_t seed{1};
};

struct OutPacket {
  std::uint64_t sensor_ns{0};  ///< [ns] sensor time the packet leaves (its last sample)
  bool imu{false};
  std::vector<std::uint8_t> bytes;  ///< the UDP payload
};

struct PacketizerStats {
  std::uint64_t packets{0}, imu_packets{0}, shots{0}, returns{0}, lost{0}, reordered{0},
      off_grid{0};
};

class LivoxPacketizer {
 public:
  explicit LivoxPacketizer(PacketizerConfig cfg = {});
  /// One frame (points with `t` relative to `stamp_ns`, any order). Returns the packets whose
  /// shots are complete; the last partial packet waits for the next frame.
  std::vector<OutPacket> frame(std::uint64_t stamp_ns,
                               const std::vector<lidar_ingest::RawPoint>& pts);
  /// Remaining partial packet (on shutdown).
  std::vector<OutPacket> flush();
  /// One IMU sample: gyro [rad/s], acc [g] (the Mid-360's units).
  OutPacket imu(std::uint64_t t_ns, const float gyro[3], const float acc_g[3]);
  /// Inject a sensor clock jump: every timestamp from now on is shifted by `ns`.
  void set_clock_offset(std::int64_t ns) { clock_offset_ = ns; }
  const PacketizerStats& stats() const { return st_; }

 private:
  using Pending = std::vector<std::pair<std::int64_t, lidar_ingest::RawPoint>>;
  /// Encodes `block` from the pending returns starting at `next` (advanced past them).
  OutPacket encode_block(std::int64_t block, Pending::iterator& next);
  void emit_until(std::int64_t block_end, std::vector<OutPacket>& out);  // blocks < block_end
  std::vector<OutPacket> faults(std::vector<OutPacket> pkts);

  PacketizerConfig cfg_;
  double shot_ns_;
  std::int64_t next_block_{-1};  ///< first block not sent yet (-1: none seen)
  Pending pending_;              ///< (shot index, point), unsent, sorted by shot
  std::int64_t clock_offset_{0};
  std::uint64_t origin_ns_{0};  ///< [ns] sensor time of shot 0 (the first frame's stamp)
  bool have_origin_{false};
  std::uint16_t udp_cnt_{0};
  std::uint8_t frame_cnt_{0};
  std::mt19937_64 rng_;
  PacketizerStats st_;
};

}  // namespace peral::livox_replay
