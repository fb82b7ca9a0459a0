#include "peral/mapping/target_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::mapping {

const Track* TargetTracker::find(std::uint32_t id) const {
  for (const auto& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

double TargetTracker::support(const Track& t, const VoxelQuery& map) const {
  // Voxels the map no longer knows (never the case for an octree that only updates) say nothing.
  std::size_t occupied = 0, known = 0;
  for (const auto& c : t.det.cells) {
    const VoxelState s = map(c);
    if (s == VoxelState::Unknown) continue;
    ++known;
    occupied += s == VoxelState::Occupied ? 1 : 0;
  }
  return known == 0 ? 1.0 : double(occupied) / double(known);
}

TrackerEvents TargetTracker::update(const std::vector<Detection>& dets, std::int64_t t_ns,
                                    const VoxelQuery& map) {
  TrackerEvents ev;
  std::vector<bool> matched(tracks_.size(), false);
  // 1. Associate: greedy nearest live (not retracted) track in XY within the gate.
  for (const auto& d : dets) {
    int best = -1;
    double best_d = cfg_.gate;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (matched[i] || tracks_[i].state == TrackState::Retracted) continue;
      const double dist = (tracks_[i].det.position - d.position).head<2>().norm();
      if (dist <= best_d) {
        best_d = dist;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) {
      Track t;
      t.id = next_id_++;
      t.det = d;
      t.first_seen_ns = t_ns;
      tracks_.push_back(std::move(t));
      matched.push_back(true);
      best = static_cast<int>(tracks_.size()) - 1;
    } else {
      auto& t = tracks_[best];
      const double a = cfg_.smoothing;
      t.det.position = (1 - a) * t.det.position + a * d.position;
      t.det.extent = (1 - a) * t.det.extent + a * d.extent;
      t.det.yaw = d.yaw;
      t.det.voxels = d.voxels;
      t.det.fill = d.fill;
      t.det.split = d.split;
      t.det.shape = d.shape;
      t.det.cells = d.cells;
      matched[best] = true;
    }
    // 2. Evidence: hits, confidence, confirmation.
    auto& t = tracks_[best];
    ++t.hits;
    t.misses = 0;
    t.low_support = 0;
    t.support = 1.0;
    t.last_seen_ns = t_ns;
    t.confidence = 1.0 - std::exp(-t.hits / cfg_.confidence_hits);
    if (t.state == TrackState::Tentative && t.hits >= cfg_.confirm_hits) {
      t.state = TrackState::Confirmed;
      t.confirmed_ns = t_ns;
      ev.confirmed.push_back(t.id);
    }
  }
  // 3. Unmatched: tentative tracks count misses; confirmed ones are checked against the map.
  for (std::size_t i = 0; i < matched.size(); ++i) {
    auto& t = tracks_[i];
    if (matched[i] || t.state == TrackState::Retracted) continue;
    ++t.misses;
    if (t.state != TrackState::Confirmed || !map) continue;
    t.support = support(t, map);
    t.confidence = (1.0 - std::exp(-t.hits / cfg_.confidence_hits)) * t.support;
    t.low_support = t.support < cfg_.support_min ? t.low_support + 1 : 0;
    if (t.low_support >= cfg_.retract_passes) {
      t.state = TrackState::Retracted;
      t.retracted_ns = t_ns;
      ev.retracted.push_back(t.id);
    }
  }
  // 4. Forget tentative tracks that stopped appearing and the oldest retracted ones.
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) {
                                 return t.state == TrackState::Tentative &&
                                        t.misses >= cfg_.max_misses;
                               }),
                tracks_.end());
  std::size_t retracted = 0;
  for (const auto& t : tracks_) retracted += t.state == TrackState::Retracted ? 1 : 0;
  for (auto it = tracks_.begin(); retracted > cfg_.max_retracted && it != tracks_.end();) {
    if (it->state == TrackState::Retracted) {
      it = tracks_.erase(it);
      --retracted;
    } else {
      ++it;
    }
  }
  return ev;
}

}  // namespace peral::mapping
