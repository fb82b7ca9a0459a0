#include "peral/metrics/run_csv.hpp"

#include "peral/util/number_format.hpp"

namespace peral::metrics {

using util::csv_number;

const std::string& TimeseriesCsv::header() {
  static const std::string h =
      "t_s,truth_x_m,truth_y_m,truth_z_m,est_x_m,est_y_m,est_z_m,ref_x_m,ref_y_m,tracking_error_m,"
      "progress,unit_pitch_deg,unit_roll_deg,lidar_pitch_deg,motor_power_w,speed_mps,"
      "completeness,completeness_near_ground,excitation_amplitude\n";
  return h;
}

void TimeseriesCsv::add(const TimeseriesRow& r) {
  rows_ += csv_number(r.t_s, 3) + "," + csv_number(r.truth_x_m) + "," + csv_number(r.truth_y_m) +
           "," + csv_number(r.truth_z_m) + "," + csv_number(r.est_x_m) + "," +
           csv_number(r.est_y_m) + "," + csv_number(r.est_z_m) + "," + csv_number(r.ref_x_m) + "," +
           csv_number(r.ref_y_m) + "," + csv_number(r.tracking_error_m) + "," +
           csv_number(r.progress, 5) + "," + csv_number(r.unit_pitch_deg, 4) + "," +
           csv_number(r.unit_roll_deg, 4) + "," + csv_number(r.lidar_pitch_deg, 4) + "," +
           csv_number(r.motor_power_w, 4) + "," + csv_number(r.speed_mps, 4) + "," +
           csv_number(r.completeness, 5) + "," + csv_number(r.completeness_near_ground, 5) + "," +
           csv_number(r.excitation_amplitude, 4) + "\n";
}

std::string completeness_csv(const CompletenessSeries& series) {
  std::string s = "t_s,completeness,completeness_near_ground,occupied_voxels\n";
  for (const auto& c : series.samples())
    s += csv_number(c.t, 3) + "," + csv_number(c.total, 5) + "," + csv_number(c.near_ground, 5) +
         "," + std::to_string(c.occupied) + "\n";
  return s;
}

std::string reference_csv(const ReferencePath& ref) {
  std::string s = "t_s,x_m,y_m,yaw_rad\n";
  for (const auto& p : ref.samples())
    s += csv_number(ref.start() + p.t, 3) + "," + csv_number(p.x) + "," + csv_number(p.y) + "," +
         csv_number(p.yaw) + "\n";
  return s;
}

}  // namespace peral::metrics
