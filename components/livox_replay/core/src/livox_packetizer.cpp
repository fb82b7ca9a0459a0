#include "peral/livox_replay/livox_packetizer.hpp"

#include <algorithm>
#include <cmath>

#include "peral/lidar_ingest/livox_packet.hpp"

namespace peral::livox_replay {

namespace livox = peral::lidar_ingest::livox;

LivoxPacketizer::LivoxPacketizer(PacketizerConfig cfg)
    : cfg_(cfg), shot_ns_(1e9 / cfg.points_per_second), rng_(cfg.seed) {}

std::vector<OutPacket> LivoxPacketizer::frame(std::uint64_t stamp_ns,
                                              const std::vector<lidar_ingest::RawPoint>& pts) {
  // 1. Place every return on the sensor's shot grid (absolute shot index from its time).
  const auto n_pp = static_cast<std::int64_t>(cfg_.points_per_packet);
  std::int64_t last_shot = -1;
  // The grid starts at the first frame's stamp (a system-clock stamp is not a multiple of the
  // shot period); integer nanoseconds keep it exact over hours.
  if (!have_origin_) origin_ns_ = stamp_ns, have_origin_ = true;
  const auto old_end = static_cast<std::ptrdiff_t>(pending_.size());
  for (const auto& p : pts) {
    const std::int64_t t_ns = static_cast<std::int64_t>(stamp_ns - origin_ns_) +
                              std::llround(static_cast<double>(p.t) * 1e9);
    const double k = static_cast<double>(t_ns) / shot_ns_;
    const auto shot = static_cast<std::int64_t>(std::llround(k));
    if (std::abs(k - static_cast<double>(shot)) > 0.25)
      ++st_.off_grid;  // not from a sensor at this rate
    pending_.emplace_back(shot, p);
    last_shot = std::max(last_shot, shot);
  }
  ++frame_cnt_;
  std::vector<OutPacket> out;
  if (last_shot < 0) return out;
  // What was pending is sorted already: sort the new returns and merge (stable: a later return
  // on the same shot stays behind the earlier one and overwrites it in its packet).
  const auto by_shot = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::stable_sort(pending_.begin() + old_end, pending_.end(), by_shot);
  std::inplace_merge(pending_.begin(), pending_.begin() + old_end, pending_.end(), by_shot);
  if (next_block_ < 0) next_block_ = pending_.front().first / n_pp;
  // 2. Every block before the one holding the newest shot is complete: send it.
  emit_until(last_shot / n_pp, out);
  return faults(std::move(out));
}

std::vector<OutPacket> LivoxPacketizer::flush() {
  std::vector<OutPacket> out;
  if (!pending_.empty()) emit_until(pending_.back().first / cfg_.points_per_packet + 1, out);
  return faults(std::move(out));
}

void LivoxPacketizer::emit_until(std::int64_t block_end, std::vector<OutPacket>& out) {
  auto next = pending_.begin();  // sent returns leave `pending_` once, not per packet
  for (; next_block_ >= 0 && next_block_ < block_end; ++next_block_)
    out.push_back(encode_block(next_block_, next));
  pending_.erase(pending_.begin(), next);
}

OutPacket LivoxPacketizer::encode_block(std::int64_t block, Pending::iterator& next) {
  const auto n_pp = static_cast<std::int64_t>(cfg_.points_per_packet);
  const std::int64_t first = block * n_pp;
  std::vector<lidar_ingest::LivoxPoint> shots(static_cast<std::size_t>(n_pp),
                                              lidar_ingest::LivoxPoint{0.f, 0.f, 0.f, 0, 0, 0});
  // Returns of this block are the next ones of `pending_` (it is sorted).
  auto& it = next;
  for (; it != pending_.end() && it->first < first + n_pp; ++it) {
    if (it->first < first) continue;  // older than the first block sent: cannot be represented
    auto& s = shots[static_cast<std::size_t>(it->first - first)];
    s.x = it->second.x, s.y = it->second.y, s.z = it->second.z;
    s.reflectivity = static_cast<std::uint8_t>(std::clamp(it->second.intensity, 0.f, 255.f));
    ++st_.returns;
  }
  lidar_ingest::LivoxHeader h;
  h.version = 0;
  h.udp_cnt = udp_cnt_++;
  h.frame_cnt = frame_cnt_;
  h.time_type = 0;  // since power-on
  h.time_interval = static_cast<std::uint16_t>(
      std::llround(static_cast<double>(n_pp - 1) * shot_ns_ / 100.0));  // [0.1 us]
  h.timestamp =
      origin_ns_ + static_cast<std::uint64_t>(std::llround(static_cast<double>(first) * shot_ns_) +
                                              clock_offset_);
  OutPacket p;
  p.sensor_ns = origin_ns_ + static_cast<std::uint64_t>(
                                 std::llround(static_cast<double>(first + n_pp - 1) * shot_ns_));
  p.bytes = livox::encode_points(h, shots);
  st_.shots += static_cast<std::uint64_t>(n_pp);
  ++st_.packets;
  return p;
}

OutPacket LivoxPacketizer::imu(std::uint64_t t_ns, const float gyro[3], const float acc_g[3]) {
  lidar_ingest::LivoxHeader h;
  h.timestamp = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_ns) + clock_offset_);
  h.time_type = 0;
  lidar_ingest::LivoxImu m{};
  for (int k = 0; k < 3; ++k) m.gyro[k] = gyro[k], m.acc[k] = acc_g[k];
  ++st_.imu_packets;
  return OutPacket{t_ns, true, livox::encode_imu(h, m)};
}

std::vector<OutPacket> LivoxPacketizer::faults(std::vector<OutPacket> pkts) {
  if (cfg_.loss <= 0.0 && cfg_.reorder <= 0.0) return pkts;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<OutPacket> out;
  out.reserve(pkts.size());
  for (auto& p : pkts) {
    if (u(rng_) < cfg_.loss) {
      ++st_.lost;
      continue;
    }
    out.push_back(std::move(p));
  }
  for (std::size_t i = 0; i + 1 < out.size(); ++i)
    if (u(rng_) < cfg_.reorder) {
      std::swap(out[i].bytes, out[i + 1].bytes);  // send order kept, contents swapped
      ++st_.reordered;
      ++i;
    }
  return out;
}

}  // namespace peral::livox_replay
