#include "peral/mapping/target_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace peral::mapping {

std::vector<std::uint32_t> TargetTracker::update(const std::vector<Detection>& dets, std::int64_t t_ns) {
  std::vector<std::uint32_t> confirmed_now;
  std::vector<bool> matched(tracks_.size(), false);
  for (const auto& d : dets) {
    // Greedy nearest unmatched track in XY within the gate.
    int best = -1;
    double best_d = cfg_.gate;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (matched[i]) continue;
      const double dist = (tracks_[i].det.position - d.position).head<2>().norm();
      if (dist <= best_d) { best_d = dist; best = static_cast<int>(i); }
    }
    if (best < 0) {
      Track t;
      t.id = next_id_++;
      t.det = d;
      t.first_seen_ns = t_ns;
      tracks_.push_back(t);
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
      matched[best] = true;
    }
    auto& t = tracks_[best];
    ++t.hits;
    t.misses = 0;
    t.confidence = 1.0 - std::exp(-t.hits / cfg_.confidence_hits);
    if (!t.confirmed && t.hits >= cfg_.confirm_hits) {
      t.confirmed = true;
      confirmed_now.push_back(t.id);
    }
  }
  for (std::size_t i = 0; i < matched.size(); ++i)
    if (!matched[i]) ++tracks_[i].misses;
  // The map keeps what it saw, so a confirmed target stays; tentative ones must keep appearing.
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return !t.confirmed && t.misses >= cfg_.max_misses; }),
                tracks_.end());
  return confirmed_now;
}

}  // namespace peral::mapping
