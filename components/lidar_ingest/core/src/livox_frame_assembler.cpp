#include "peral/lidar_ingest/livox_frame_assembler.hpp"

namespace peral::ingest {

std::vector<AssembledFrame> LivoxFrameAssembler::add(const LivoxPacket& p) {
  std::vector<AssembledFrame> done;
  if (!p.ok || p.points.empty() || period_ns_ == 0) return done;
  ++st_.packets;
  if (last_udp_cnt_ && p.header.udp_cnt != 0) {
    const std::uint16_t expect = static_cast<std::uint16_t>(*last_udp_cnt_ + 1);
    st_.lost_packets += static_cast<std::uint16_t>(p.header.udp_cnt - expect);
  }
  last_udp_cnt_ = p.header.udp_cnt;
  for (const auto& q : p.points) {
    ++st_.points;
    if (!started_) {
      window_ = q.t_ns - q.t_ns % period_ns_;
      cur_.stamp_ns = window_;
      started_ = true;
    }
    if (q.t_ns < window_) {
      ++st_.late_points;
      continue;
    }
    if (q.t_ns >= window_ + period_ns_) {
      if (!cur_.points.empty()) {
        done.push_back(std::move(cur_));
        ++st_.frames;
      }
      window_ = q.t_ns - q.t_ns % period_ns_;
      cur_ = AssembledFrame{window_, {}};
    }
    cur_.points.push_back({q.x, q.y, q.z, static_cast<float>(q.reflectivity),
                           static_cast<float>(static_cast<double>(q.t_ns - window_) * 1e-9)});
  }
  return done;
}

std::optional<AssembledFrame> LivoxFrameAssembler::flush() {
  if (cur_.points.empty()) return std::nullopt;
  AssembledFrame f = std::move(cur_);
  cur_ = AssembledFrame{window_ + period_ns_, {}};
  ++st_.frames;
  return f;
}

}  // namespace peral::ingest
