#pragma once
// The per-run result record: written by the metrics component (metrics.yaml), read by the
// experiment runner. One schema, defined here only.
#include <map>
#include <string>

namespace peral::metrics {

struct RunMetrics {
  std::string status{"ok"};   ///< ok | failed
  std::string reason;         ///< why it failed (empty when ok)
  double duration_s{0.0};     ///< [s] simulated time covered
  double completeness{-1.0};  ///< [0..1], -1 = no reference
  double completeness_near_ground{-1.0};
  double tracking_error_mean_m{-1.0};  ///< -1 = no reference trajectory
  double tracking_error_max_m{-1.0};
  double ate_rmse_m{-1.0};  ///< -1 = no odometry
  double drift_pct{-1.0};
  double energy_j{-1.0};    ///< -1 = no ground truth
  int target_detected{-1};  ///< 1/0, -1 = no target in this world
  double target_error_m{-1.0};
  double time_to_detect_s{-1.0};
  double path_length_m{0.0};        ///< [m] true distance travelled
  double reached_height_m{0.0};     ///< [m] highest truth z above the start z (slopes)
  double lidar_pitch_rms_deg{0.0};  ///< [deg] drive-unit swing RMS
  double lidar_pitch_max_deg{0.0};
  double lidar_height_m{-1.0};  ///< [m] mean LiDAR height above the local floor, -1 = no truth
  int false_targets{-1};  ///< distinct tracks confirmed away from every true target; -1 = none seen
  double motion_end_s{-1.0};  ///< [s] last time the robot moved (> 5 cm/s), -1 = never
  // Map score (filled by the experiment runner from map.bt and the survey reference, -1 = n/a):
  double completeness_exact{-1.0};  ///< exact voxel-key intersection
  double completeness_roi{-1.0};    ///< robust completeness in the declared region of interest
  double completeness_roi_near_ground{-1.0};
  double map_precision{-1.0};              ///< share of map voxels within tolerance of the survey
  std::map<std::string, double> recall;    ///< robust completeness per survey category
  std::map<std::string, double> counters;  ///< message counts etc.
};

std::string to_yaml(const RunMetrics& m);
/// Parse metrics.yaml text; false with `why` on malformed input (missing keys keep defaults).
bool from_yaml(const std::string& text, RunMetrics& out, std::string* why = nullptr);

}  // namespace peral::metrics
