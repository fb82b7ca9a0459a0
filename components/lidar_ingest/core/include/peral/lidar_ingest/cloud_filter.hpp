#pragma once
// Cleans one raw LiDAR frame: invalid points, blind zone, the robot's own body, range crop,
// time checks and ordering, optional downsampling. Every drop is counted by reason.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace peral::lidar_ingest {

struct RawPoint {
  float x, y, z;
  float intensity;
  float t;  ///< [s] offset from the frame stamp
};

struct CloudFilterConfig {
  double blind{0.1};       ///< [m] points closer to the sensor origin are dropped
  double max_range{40.0};  ///< [m] points farther are dropped
  bool self_box{true};     ///< drop points inside the self box (LiDAR frame)
  std::array<double, 3> self_box_min{-0.06, -0.06,
                                     -0.20};            ///< [m] mast below the LiDAR, LiDAR frame
  std::array<double, 3> self_box_max{0.06, 0.06, 0.0};  ///< [m]
  bool self_sphere{true};                               ///< drop points inside the self sphere
  std::array<double, 3> self_sphere_centre{0.0, 0.0, -0.175};  ///< [m] shell centre, LiDAR frame
  double self_sphere_radius{0.16};                             ///< [m] shell radius plus margin
  double max_time_span{0.2};        ///< [s] points with t outside [0, span] are dropped
  bool reject_nonmonotonic{false};  ///< reject the frame if times are out of order (else sort)
  std::string downsample{"none"};   ///< none | voxel | skip
  double voxel{0.05};               ///< [m] voxel edge for downsample=voxel
  int skip{2};                      ///< keep every n-th point for downsample=skip
};

struct CloudFilterStats {
  std::uint64_t in{0}, out{0};
  std::uint64_t nonfinite{0}, zero{0}, blind{0}, self{0}, range{0}, bad_time{0}, downsampled{0};
  std::uint64_t nonmonotonic{0};  ///< adjacent pairs with decreasing t in the input
  bool sorted{false};             ///< the output had to be re-sorted
  bool rejected{false};           ///< whole frame rejected (reason in `why`)
  std::string why;
};

class CloudFilter {
 public:
  explicit CloudFilter(CloudFilterConfig cfg = {});
  /// Filters `in` into `out` (cleared first). Never throws.
  CloudFilterStats apply(const std::vector<RawPoint>& in, std::vector<RawPoint>& out);
  const CloudFilterConfig& config() const { return cfg_; }

 private:
  CloudFilterConfig cfg_;
  std::vector<std::uint64_t> keys_;  ///< voxel-downsampling hash set, reused between frames
  std::vector<std::uint32_t> stamp_;
  std::uint32_t gen_{0};
};

}  // namespace peral::lidar_ingest
