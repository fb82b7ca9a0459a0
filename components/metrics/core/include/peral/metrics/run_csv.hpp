#pragma once
// The CSV schemas of a run's result files (timeseries.csv, completeness.csv, reference.csv):
// header and row format in one place, so readers (experiment plots, scripts) and the writer agree.
#include <cmath>
#include <string>

#include "peral/metrics/completeness_series.hpp"
#include "peral/metrics/reference_path.hpp"

namespace peral::metrics {

/// One timeseries.csv row; NaN = not available (an empty cell).
struct TimeseriesRow {
  double t_s{0.0};  ///< [s] since run start
  double truth_x_m{0.0}, truth_y_m{0.0}, truth_z_m{0.0};
  double est_x_m{NAN}, est_y_m{NAN}, est_z_m{NAN};  ///< odometry, NaN before the first
  double ref_x_m{NAN}, ref_y_m{NAN};                ///< reference x*(t)
  double tracking_error_m{NAN};
  double progress{NAN};  ///< along the reference [0..1]
  double unit_pitch_deg{0.0}, unit_roll_deg{0.0}, lidar_pitch_deg{0.0};
  double motor_power_w{0.0}, speed_mps{0.0};
  double completeness{NAN}, completeness_near_ground{NAN};  ///< [0..1]
  double excitation_amplitude{NAN};
};

class TimeseriesCsv {
 public:
  static const std::string& header();
  void add(const TimeseriesRow& r);
  /// Header and every row added.
  std::string text() const { return header() + rows_; }

 private:
  std::string rows_;
};

/// completeness.csv: t_s, completeness, completeness_near_ground, occupied_voxels.
std::string completeness_csv(const CompletenessSeries& series);
/// reference.csv: t_s (host time), x_m, y_m, yaw_rad.
std::string reference_csv(const ReferencePath& ref);

}  // namespace peral::metrics
