#include "peral/experiment/run_result.hpp"

#include <cmath>
#include <cstdio>

namespace peral::experiment {
namespace {

// Fixed decimals so identical runs give byte-identical rows; "not applicable" is empty.
std::string num(double v, int decimals = 6) {
  if (!std::isfinite(v) || v < 0.0) return "";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

}  // namespace

const std::vector<std::string>& runs_csv_columns() {
  static const std::vector<std::string> cols{
      "world",        "platform",        "trajectory",       "seed",           "duration_s",
      "completeness", "completeness_near_ground", "tracking_error_mean_m", "tracking_error_max_m", "ate_rmse_m",
      "energy_j",     "target_detected", "target_error_m",   "time_to_detect_s", "realtime_factor",
      // extras after the fixed columns
      "status",       "reason",          "drift_pct",        "path_length_m",  "lidar_pitch_rms_deg",
      "lidar_pitch_max_deg", "reached_height_m", "wall_s", "cpu_s", "cpu_realtime_factor", "run_dir"};
  return cols;
}

std::string runs_csv(const std::vector<RunResult>& results) {
  std::string out;
  for (const auto& c : runs_csv_columns()) out += (out.empty() ? "" : ",") + c;
  out += "\n";
  for (const auto& r : results) {
    const auto& m = r.m;
    const std::vector<std::string> row{
        r.world, r.platform, r.trajectory, std::to_string(r.job.seed), num(m.duration_s, 3), num(m.completeness, 5),
        num(m.completeness_near_ground, 5), num(m.tracking_error_mean_m, 5), num(m.tracking_error_max_m, 5),
        num(m.ate_rmse_m, 5), num(m.energy_j, 3), m.target_detected < 0 ? "" : std::to_string(m.target_detected),
        num(m.target_error_m, 4), num(m.time_to_detect_s, 3), num(r.realtime_factor, 2), m.status, quote(m.reason),
        num(m.drift_pct, 4), num(m.path_length_m, 3), num(m.lidar_pitch_rms_deg, 3), num(m.lidar_pitch_max_deg, 3),
        num(m.reached_height_m, 3), num(r.wall_s, 2), num(r.cpu_s, 2),
        num(r.cpu_s > 0 ? m.duration_s / r.cpu_s : -1.0, 2), r.run_dir};
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) line += (i ? "," : "") + row[i];
    out += line + "\n";
  }
  return out;
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') cell += '"', ++i;
      else if (c == '"') quoted = false;
      else cell += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(cell), cell.clear();
    } else if (c == '\n') {
      row.push_back(cell), cell.clear();
      rows.push_back(row), row.clear();
      any = false;
      continue;
    } else {
      cell += c;
    }
    any = true;
  }
  if (any) row.push_back(cell), rows.push_back(row);
  return rows;
}

}  // namespace peral::experiment
