#pragma once
// Tracks detections over time: nearest-neighbour association within a gate, stable ids,
// confidence 1 - exp(-hits / confidence_hits) that grows with every matching observation;
// a track is confirmed after confirm_hits; unconfirmed tracks that miss max_misses runs drop.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "peral/mapping/ground_target_detector.hpp"

namespace peral::mapping {

struct TrackerConfig {
  double gate{0.6};              ///< [m] XY association distance
  int confirm_hits{3};           ///< observations to confirm
  double confidence_hits{2.0};   ///< confidence time constant [observations]
  int max_misses{4};             ///< unconfirmed tracks drop after this many missed runs
  double smoothing{0.3};         ///< weight of a new observation in the position average
};

struct Track {
  std::uint32_t id{0};
  Detection det;           ///< smoothed
  int hits{0};
  int misses{0};
  double confidence{0.0};
  std::int64_t first_seen_ns{0};
  bool confirmed{false};
};

class TargetTracker {
 public:
  explicit TargetTracker(const TrackerConfig& cfg = {}) : cfg_(cfg) {}
  /// One detection run at time `t_ns`; returns ids confirmed in this run.
  std::vector<std::uint32_t> update(const std::vector<Detection>& dets, std::int64_t t_ns);
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  TrackerConfig cfg_;
  std::vector<Track> tracks_;
  std::uint32_t next_id_{1};
};

}  // namespace peral::mapping
