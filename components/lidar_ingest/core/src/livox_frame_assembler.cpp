#include "peral/lidar_ingest/livox_frame_assembler.hpp"

#include <cmath>

namespace peral::lidar_ingest {
namespace {
std::uint64_t to_ns(double s) {
  return s > 0 ? static_cast<std::uint64_t>(std::llround(s * 1e9)) : 0;
}
}  // namespace

LivoxFrameAssembler::LivoxFrameAssembler(AssemblerConfig cfg)
    : cfg_(cfg),
      period_ns_(to_ns(cfg.period)),
      max_jump_ns_(to_ns(cfg.max_jump)),
      max_open_ns_(to_ns(cfg.max_open)) {}

std::vector<AssembledFrame> LivoxFrameAssembler::add(const LivoxPacket& p, std::int64_t host_ns) {
  std::vector<AssembledFrame> done;
  if (!p.ok || p.points.empty() || period_ns_ == 0) return done;
  ++st_.packets;
  st_.points += p.points.size();
  seq_.add(p.header.udp_cnt);  // every packet, outliers included, so none of them reads as lost
  const std::uint64_t t = p.points.front().t_ns;
  // 1. Timeline: a time_type change restarts it; a far jump waits for a second packet to agree.
  if (started_ && p.header.time_type != time_type_) {
    ++st_.time_type_changes;
    restart(done);
  } else if (started_ && far(t, last_t_)) {
    if (!held_ || far(t, held_->t)) {
      if (held_) ++st_.outlier_packets;  // the previous held packet agreed with nothing
      held_ = Held{t, host_ns, p.points};
      return done;
    }
    ++st_.clock_jumps;
    Held h = std::move(*held_);
    restart(done);
    started_ = true;
    time_type_ = p.header.time_type;
    window_ = h.t - h.t % period_ns_;
    cur_ = AssembledFrame{window_, epoch_, {}};
    opened_host_ = h.host_ns;
    insert(h.points, h.host_ns, done);
  } else if (held_) {
    ++st_.outlier_packets;  // back on the old timeline: the held packet was a one-off
    held_.reset();
  }
  if (!started_) {
    started_ = true;
    time_type_ = p.header.time_type;
    window_ = t - t % period_ns_;
    cur_ = AssembledFrame{window_, epoch_, {}};
    opened_host_ = host_ns;
  }
  last_t_ = t;
  // 2. Points into windows.
  insert(p.points, host_ns, done);
  return done;
}

void LivoxFrameAssembler::insert(const std::vector<LivoxPoint>& pts, std::int64_t host_ns,
                                 std::vector<AssembledFrame>& done) {
  for (const auto& q : pts) {
    if (q.t_ns < window_) {
      ++st_.late_points;
      continue;
    }
    if (q.t_ns - window_ >= period_ns_) {
      close(done);
      window_ = q.t_ns - q.t_ns % period_ns_;
      cur_ = AssembledFrame{window_, epoch_, {}};
      opened_host_ = host_ns;
    }
    if (cur_.points.size() >= cfg_.max_points) {
      ++st_.overflow_points;
      continue;
    }
    cur_.points.push_back({q.x, q.y, q.z, static_cast<float>(q.reflectivity),
                           static_cast<float>(static_cast<double>(q.t_ns - window_) * 1e-9)});
  }
}

void LivoxFrameAssembler::close(std::vector<AssembledFrame>& done) {
  if (cur_.points.empty()) return;
  done.push_back(std::move(cur_));
  cur_ = AssembledFrame{window_, epoch_, {}};
  ++st_.frames;
}

void LivoxFrameAssembler::restart(std::vector<AssembledFrame>& done) {
  close(done);
  held_.reset();
  ++epoch_;
  started_ = false;
}

std::optional<AssembledFrame> LivoxFrameAssembler::tick(std::int64_t host_ns) {
  if (!started_ || cur_.points.empty() ||
      host_ns - opened_host_ < static_cast<std::int64_t>(period_ns_ + max_open_ns_))
    return std::nullopt;
  AssembledFrame f = std::move(cur_);
  window_ += period_ns_;  // the rest of this window is late from now on
  cur_ = AssembledFrame{window_, epoch_, {}};
  opened_host_ = host_ns;
  ++st_.frames;
  ++st_.stale_frames;
  return f;
}

std::optional<AssembledFrame> LivoxFrameAssembler::flush() {
  if (cur_.points.empty()) return std::nullopt;
  AssembledFrame f = std::move(cur_);
  cur_ = AssembledFrame{window_ + period_ns_, epoch_, {}};
  ++st_.frames;
  return f;
}

}  // namespace peral::lidar_ingest
