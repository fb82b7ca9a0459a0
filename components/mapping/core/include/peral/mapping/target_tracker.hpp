#pragma once
// Tracks detections over time: nearest-neighbour association within a gate, stable ids,
// confidence 1 - exp(-hits / confidence_hits) that grows with every matching observation;
// a track is confirmed after confirm_hits; unconfirmed tracks that miss max_misses runs drop.
// Tracks end: a confirmed track that no detection matches is checked against the map (its
// voxels: still occupied, or re-observed free); when less than support_min of them are still
// occupied for retract_passes passes in a row, it is retracted: it stays listed (the station
// and the metrics see the event) but never matches again; a person back there is a new track.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "peral/mapping/ground_target_detector.hpp"
#include "peral/mapping/voxel_query.hpp"

namespace peral::mapping {

struct TrackerConfig {
  double gate{0.6};             ///< [m] XY association distance
  int confirm_hits{3};          ///< observations to confirm
  double confidence_hits{2.0};  ///< confidence time constant [observations]
  int max_misses{4};            ///< unconfirmed tracks drop after this many missed runs
  double smoothing{0.3};        ///< weight of a new observation in the position average
  double support_min{
      0.5};  ///< confirmed: share of its voxels still occupied (of those the map knows)
  int retract_passes{2};          ///< passes in a row below support_min before retracting
  std::size_t max_retracted{32};  ///< retracted tracks kept listed (oldest forgotten first)
};

enum class TrackState : std::uint8_t { Tentative, Confirmed, Retracted };

struct Track {
  std::uint32_t id{0};
  Detection det;  ///< smoothed; det.cells = voxels of the last matching detection
  TrackState state{TrackState::Tentative};
  int hits{0};
  int misses{0};
  int low_support{0};  ///< passes in a row below support_min
  double confidence{0.0};
  double support{1.0};  ///< share of det.cells still occupied at the last check
  std::int64_t first_seen_ns{0};
  std::int64_t last_seen_ns{0};
  std::int64_t confirmed_ns{-1};  ///< -1: never
  std::int64_t retracted_ns{-1};  ///< -1: not retracted
  bool confirmed() const { return state == TrackState::Confirmed; }
};

struct TrackerEvents {
  std::vector<std::uint32_t> confirmed;  ///< ids confirmed in this run
  std::vector<std::uint32_t> retracted;  ///< ids retracted in this run
};

class TargetTracker {
 public:
  explicit TargetTracker(const TrackerConfig& cfg = {}) : cfg_(cfg) {}
  /// One detection run at time `t_ns`; `map` (optional) answers whether an unmatched confirmed
  /// track's voxels are still occupied (without it confirmed tracks never end).
  TrackerEvents update(const std::vector<Detection>& dets, std::int64_t t_ns,
                       const VoxelQuery& map = {});
  const std::vector<Track>& tracks() const { return tracks_; }
  const Track* find(std::uint32_t id) const;

 private:
  double support(const Track& t, const VoxelQuery& map) const;

  TrackerConfig cfg_;
  std::vector<Track> tracks_;
  std::uint32_t next_id_{1};
};

}  // namespace peral::mapping
