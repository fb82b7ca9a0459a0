#include "peral/metrics/run_metrics.hpp"

#include <yaml-cpp/yaml.h>

namespace peral::metrics {
namespace {

template <class T>
void get(const YAML::Node& n, const char* key, T& v) {
  if (n[key]) v = n[key].as<T>();
}

}  // namespace

std::string to_yaml(const RunMetrics& m) {
  YAML::Emitter e;
  e.SetDoublePrecision(9);
  e << YAML::BeginMap;
  e << YAML::Key << "status" << YAML::Value << m.status;
  e << YAML::Key << "reason" << YAML::Value << m.reason;
  e << YAML::Key << "duration_s" << YAML::Value << m.duration_s;
  e << YAML::Key << "completeness" << YAML::Value << m.completeness;
  e << YAML::Key << "completeness_near_ground" << YAML::Value << m.completeness_near_ground;
  e << YAML::Key << "tracking_error_mean_m" << YAML::Value << m.tracking_error_mean_m;
  e << YAML::Key << "tracking_error_max_m" << YAML::Value << m.tracking_error_max_m;
  e << YAML::Key << "ate_rmse_m" << YAML::Value << m.ate_rmse_m;
  e << YAML::Key << "drift_pct" << YAML::Value << m.drift_pct;
  e << YAML::Key << "energy_j" << YAML::Value << m.energy_j;
  e << YAML::Key << "target_detected" << YAML::Value << m.target_detected;
  e << YAML::Key << "target_error_m" << YAML::Value << m.target_error_m;
  e << YAML::Key << "time_to_detect_s" << YAML::Value << m.time_to_detect_s;
  e << YAML::Key << "path_length_m" << YAML::Value << m.path_length_m;
  e << YAML::Key << "reached_height_m" << YAML::Value << m.reached_height_m;
  e << YAML::Key << "lidar_pitch_rms_deg" << YAML::Value << m.lidar_pitch_rms_deg;
  e << YAML::Key << "lidar_pitch_max_deg" << YAML::Value << m.lidar_pitch_max_deg;
  e << YAML::Key << "lidar_height_m" << YAML::Value << m.lidar_height_m;
  e << YAML::Key << "false_targets" << YAML::Value << m.false_targets;
  e << YAML::Key << "motion_end_s" << YAML::Value << m.motion_end_s;
  e << YAML::Key << "completeness_exact" << YAML::Value << m.completeness_exact;
  e << YAML::Key << "completeness_roi" << YAML::Value << m.completeness_roi;
  e << YAML::Key << "completeness_roi_near_ground" << YAML::Value << m.completeness_roi_near_ground;
  e << YAML::Key << "map_precision" << YAML::Value << m.map_precision;
  e << YAML::Key << "recall" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : m.recall) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "counters" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : m.counters) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

bool from_yaml(const std::string& text, RunMetrics& m, std::string* why) {
  try {
    const YAML::Node n = YAML::Load(text);
    if (!n.IsMap()) {
      if (why) *why = "not a YAML map";
      return false;
    }
    get(n, "status", m.status);
    get(n, "reason", m.reason);
    get(n, "duration_s", m.duration_s);
    get(n, "completeness", m.completeness);
    get(n, "completeness_near_ground", m.completeness_near_ground);
    get(n, "tracking_error_mean_m", m.tracking_error_mean_m);
    get(n, "tracking_error_max_m", m.tracking_error_max_m);
    get(n, "ate_rmse_m", m.ate_rmse_m);
    get(n, "drift_pct", m.drift_pct);
    get(n, "energy_j", m.energy_j);
    get(n, "target_detected", m.target_detected);
    get(n, "target_error_m", m.target_error_m);
    get(n, "time_to_detect_s", m.time_to_detect_s);
    get(n, "path_length_m", m.path_length_m);
    get(n, "reached_height_m", m.reached_height_m);
    get(n, "lidar_pitch_rms_deg", m.lidar_pitch_rms_deg);
    get(n, "lidar_pitch_max_deg", m.lidar_pitch_max_deg);
    get(n, "lidar_height_m", m.lidar_height_m);
    get(n, "false_targets", m.false_targets);
    get(n, "motion_end_s", m.motion_end_s);
    get(n, "completeness_exact", m.completeness_exact);
    get(n, "completeness_roi", m.completeness_roi);
    get(n, "completeness_roi_near_ground", m.completeness_roi_near_ground);
    get(n, "map_precision", m.map_precision);
    if (n["recall"] && n["recall"].IsMap())
      for (const auto& kv : n["recall"])
        m.recall[kv.first.as<std::string>()] = kv.second.as<double>();
    if (n["counters"] && n["counters"].IsMap())
      for (const auto& kv : n["counters"])
        m.counters[kv.first.as<std::string>()] = kv.second.as<double>();
    return true;
  } catch (const YAML::Exception& ex) {
    if (why) *why = ex.what();
    return false;
  }
}

}  // namespace peral::metrics
