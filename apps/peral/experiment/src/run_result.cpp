#include "peral/experiment/run_result.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>

#include "peral/util/number_format.hpp"

namespace peral::experiment {
namespace {

// Fixed decimals so identical runs give byte-identical rows; "not applicable" (< 0) is empty.
std::string num(double v, int decimals = 6) {
  return v < 0.0 ? std::string() : util::csv_number(v, decimals);
}

std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

// One column of runs.csv: how to write it and how to read it back (merge, summaries).
struct Column {
  const char* name;
  std::function<std::string(const RunResult&)> get;
  std::function<void(RunResult&, const std::string&)> set;
};

double parse_num(const std::string& s) {
  return s.empty() ? -1.0 : std::strtod(s.c_str(), nullptr);
}

Column dbl(const char* name, double metrics::RunMetrics::*f, int decimals) {
  return {name, [f, decimals](const RunResult& r) { return num(r.m.*f, decimals); },
          [f](RunResult& r, const std::string& s) { r.m.*f = parse_num(s); }};
}
Column integer(const char* name, int metrics::RunMetrics::*f) {
  return {
      name, [f](const RunResult& r) { return r.m.*f < 0 ? std::string() : std::to_string(r.m.*f); },
      [f](RunResult& r, const std::string& s) { r.m.*f = s.empty() ? -1 : std::atoi(s.c_str()); }};
}
Column recall(const char* category) {
  return {nullptr,
          [category](const RunResult& r) {
            auto it = r.m.recall.find(category);
            return it == r.m.recall.end() ? std::string() : num(it->second, 5);
          },
          [category](RunResult& r, const std::string& s) {
            if (!s.empty()) r.m.recall[category] = parse_num(s);
          }};
}

const std::vector<std::string> kRecallCategories{"floor",     "wall",       "ceiling",
                                                 "furniture", "low_object", "target"};

const std::vector<Column>& columns() {
  using M = metrics::RunMetrics;
  static const std::vector<Column> cols = [] {
    std::vector<Column> c{
        {"world", [](const RunResult& r) { return r.world; },
         [](RunResult& r, const std::string& s) { r.world = s; }},
        {"platform", [](const RunResult& r) { return r.platform; },
         [](RunResult& r, const std::string& s) { r.platform = s; }},
        {"trajectory", [](const RunResult& r) { return r.trajectory; },
         [](RunResult& r, const std::string& s) { r.trajectory = s; }},
        {"seed", [](const RunResult& r) { return std::to_string(r.job.seed); },
         [](RunResult& r, const std::string& s) {
           r.job.seed = std::strtoull(s.c_str(), nullptr, 10);
         }},
        dbl("duration_s", &M::duration_s, 3),
        dbl("completeness", &M::completeness, 5),
        dbl("completeness_near_ground", &M::completeness_near_ground, 5),
        dbl("tracking_error_mean_m", &M::tracking_error_mean_m, 5),
        dbl("tracking_error_max_m", &M::tracking_error_max_m, 5),
        dbl("ate_rmse_m", &M::ate_rmse_m, 5),
        dbl("energy_j", &M::energy_j, 3),
        integer("target_detected", &M::target_detected),
        dbl("target_error_m", &M::target_error_m, 4),
        dbl("time_to_detect_s", &M::time_to_detect_s, 3),
        {"realtime_factor", [](const RunResult& r) { return num(r.realtime_factor, 2); },
         [](RunResult& r, const std::string& s) {
           r.realtime_factor = std::max(0.0, parse_num(s));
         }},
        // extras after the fixed columns
        {"status", [](const RunResult& r) { return r.m.status; },
         [](RunResult& r, const std::string& s) { r.m.status = s; }},
        {"reason", [](const RunResult& r) { return quote(r.m.reason); },
         [](RunResult& r, const std::string& s) { r.m.reason = s; }},
        dbl("completeness_roi", &M::completeness_roi, 5),
        dbl("completeness_roi_near_ground", &M::completeness_roi_near_ground, 5),
        dbl("map_precision", &M::map_precision, 5),
        integer("false_targets", &M::false_targets),
        dbl("lidar_height_m", &M::lidar_height_m, 4),
        dbl("completeness_exact", &M::completeness_exact, 5),
        dbl("motion_end_s", &M::motion_end_s, 2),
        dbl("drift_pct", &M::drift_pct, 4),
        dbl("path_length_m", &M::path_length_m, 3),
        dbl("lidar_pitch_rms_deg", &M::lidar_pitch_rms_deg, 3),
        dbl("lidar_pitch_max_deg", &M::lidar_pitch_max_deg, 3),
        dbl("reached_height_m", &M::reached_height_m, 3)};
    static std::vector<std::string> names;
    for (const auto& cat : kRecallCategories) names.push_back("recall_" + cat);
    for (std::size_t i = 0; i < kRecallCategories.size(); ++i) {
      Column col = recall(kRecallCategories[i].c_str());
      col.name = names[i].c_str();
      c.push_back(col);
    }
    // Timing: machine- and load-dependent, the only columns a rerun may change.
    c.push_back(
        {"wall_s", [](const RunResult& r) { return num(r.wall_s, 2); },
         [](RunResult& r, const std::string& s) { r.wall_s = std::max(0.0, parse_num(s)); }});
    c.push_back(
        {"cpu_s", [](const RunResult& r) { return num(r.cpu_s, 2); },
         [](RunResult& r, const std::string& s) { r.cpu_s = std::max(0.0, parse_num(s)); }});
    c.push_back(
        {"cpu_realtime_factor",
         [](const RunResult& r) { return num(r.cpu_s > 0 ? r.m.duration_s / r.cpu_s : -1.0, 2); },
         [](RunResult&, const std::string&) {}});
    c.push_back({"run_dir", [](const RunResult& r) { return r.run_dir; },
                 [](RunResult& r, const std::string& s) { r.run_dir = s; }});
    return c;
  }();
  return cols;
}

}  // namespace

const std::vector<std::string>& runs_csv_columns() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& c : columns()) n.push_back(c.name);
    return n;
  }();
  return names;
}

const std::vector<std::string>& timing_columns() {
  static const std::vector<std::string> t{"realtime_factor", "wall_s", "cpu_s",
                                          "cpu_realtime_factor"};
  return t;
}

std::string runs_csv(const std::vector<RunResult>& results) {
  std::string out;
  for (const auto& c : runs_csv_columns()) out += (out.empty() ? "" : ",") + c;
  out += "\n";
  for (const auto& r : results) {
    std::string line;
    for (const auto& c : columns()) {
      if (&c != &columns().front()) line += ',';
      line += c.get(r);
    }
    out += line + "\n";
  }
  return out;
}

bool read_runs_csv(const std::string& text, std::vector<RunResult>& out, std::string* why) {
  const auto rows = parse_csv(text);
  if (rows.empty()) {
    if (why) *why = "empty runs.csv";
    return false;
  }
  const auto& head = rows[0];
  std::vector<const Column*> by_index(head.size(), nullptr);
  for (std::size_t i = 0; i < head.size(); ++i)
    for (const auto& c : columns())
      if (head[i] == c.name) by_index[i] = &c;
  for (const char* need : {"world", "platform", "trajectory", "seed", "status"})
    if (std::find(head.begin(), head.end(), need) == head.end()) {
      if (why) *why = std::string("runs.csv has no column '") + need + "'";
      return false;
    }
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].size() != head.size()) {
      if (why)
        *why = "runs.csv row " + std::to_string(r + 1) + " has " + std::to_string(rows[r].size()) +
               " cells, the header " + std::to_string(head.size());
      return false;
    }
    RunResult res;
    for (std::size_t i = 0; i < head.size(); ++i)
      if (by_index[i]) by_index[i]->set(res, rows[r][i]);
    out.push_back(std::move(res));
  }
  return true;
}

std::map<std::string, double> read_profile_cpu(const std::string& path) {
  std::map<std::string, double> cpu;
  std::ifstream in(path);
  if (!in) return cpu;
  std::stringstream ss;
  ss << in.rdbuf();
  const auto rows = parse_csv(ss.str());
  if (rows.empty()) return cpu;
  // Columns by name, so a profile with more columns still reads. A component row's `component`
  // cell is its instance name (`name` holds its type).
  const auto col = [&](const char* n) {
    const auto it = std::find(rows[0].begin(), rows[0].end(), n);
    return it == rows[0].end() ? std::size_t(-1) : std::size_t(it - rows[0].begin());
  };
  const std::size_t kind = col("kind"), name = col("component"), cpu_s = col("cpu_s");
  if (kind == std::size_t(-1) || name == std::size_t(-1) || cpu_s == std::size_t(-1)) return cpu;
  const std::size_t need = std::max({kind, name, cpu_s});
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    if (row.size() <= need || row[kind] != "component" || row[name].empty()) continue;
    char* end = nullptr;
    const double v = std::strtod(row[cpu_s].c_str(), &end);
    if (end != row[cpu_s].c_str() && std::isfinite(v) && v >= 0.0) cpu[row[name]] += v;
  }
  return cpu;
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"')
        cell += '"', ++i;
      else if (c == '"')
        quoted = false;
      else
        cell += c;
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
