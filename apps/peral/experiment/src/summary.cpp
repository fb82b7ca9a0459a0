#include "peral/experiment/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include "peral/util/number_format.hpp"

namespace peral::experiment {
namespace {

struct Stat {
  double mean{0}, std{0};
  std::size_t n{0};
};

// Mean and sample std over the ok runs where the value applies (>= 0).
Stat stat(const std::vector<const RunResult*>& runs,
          const std::function<double(const RunResult&)>& f) {
  Stat s;
  double sum = 0, sq = 0;
  for (const auto* r : runs) {
    const double v = f(*r);
    if (!std::isfinite(v) || v < 0) continue;
    sum += v;
    sq += v * v;
    ++s.n;
  }
  if (s.n == 0) return s;
  const auto n = static_cast<double>(s.n);
  s.mean = sum / n;
  s.std = s.n > 1 ? std::sqrt(std::max(0.0, (sq - n * s.mean * s.mean) / (n - 1))) : 0.0;
  return s;
}

std::string pm(const Stat& s, double scale, int decimals) {
  if (s.n == 0) return "–";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f ± %.*f", decimals, s.mean * scale, decimals, s.std * scale);
  return b;
}

std::string fmt_res(double r) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2g m", r);
  return b;
}

struct Row {
  std::string label;
  std::size_t ok{0}, total{0};
  std::vector<std::string> cells;
};

const std::vector<std::string> kBaseHeads{
    "runs ok",         "completeness [%]",    "ROI [%]",
    "near-ground [%]", "ROI near-ground [%]", "precision [%]",
    "exact [%]",       "track err mean [m]",  "track err max [m]",
    "ATE [m]",         "energy [J]",          "target found",
    "false targets",   "time to detect [s]",  "LiDAR height [m]",
    "realtime factor"};

// The climb column only matters for slopes: shown when some run got 10 cm above its start.
bool show_climb(const std::vector<RunResult>& results) {
  return std::any_of(results.begin(), results.end(),
                     [](const RunResult& r) { return r.m.reached_height_m > 0.1; });
}

std::vector<std::string> heads(const std::vector<RunResult>& results) {
  auto h = kBaseHeads;
  if (show_climb(results)) h.push_back("climbed [m]");
  return h;
}

std::vector<Row> rows(const ExperimentSpec& spec, const std::vector<RunResult>& results) {
  std::vector<Row> out;
  const bool climb = show_climb(results);
  for (std::size_t p = 0; p < spec.platforms.size(); ++p) {
    std::vector<const RunResult*> ok;
    Row row;
    row.label = spec.platforms[p].label;
    for (const auto& r : results) {
      if (r.job.platform != p) continue;
      ++row.total;
      if (r.m.status == "ok") ok.push_back(&r);
    }
    if (row.total == 0) continue;
    row.ok = ok.size();
    std::size_t with_target = 0, found = 0;
    for (const auto* r : ok)
      if (r->m.target_detected >= 0) ++with_target, found += r->m.target_detected;
    row.cells = {std::to_string(row.ok) + "/" + std::to_string(row.total),
                 pm(stat(ok, [](auto& r) { return r.m.completeness; }), 100, 1),
                 pm(stat(ok, [](auto& r) { return r.m.completeness_roi; }), 100, 1),
                 pm(stat(ok, [](auto& r) { return r.m.completeness_near_ground; }), 100, 1),
                 pm(stat(ok, [](auto& r) { return r.m.completeness_roi_near_ground; }), 100, 1),
                 pm(stat(ok, [](auto& r) { return r.m.map_precision; }), 100, 1),
                 pm(stat(ok, [](auto& r) { return r.m.completeness_exact; }), 100, 1),
                 pm(stat(ok, [](auto& r) { return r.m.tracking_error_mean_m; }), 1, 3),
                 pm(stat(ok, [](auto& r) { return r.m.tracking_error_max_m; }), 1, 3),
                 pm(stat(ok, [](auto& r) { return r.m.ate_rmse_m; }), 1, 3),
                 pm(stat(ok, [](auto& r) { return r.m.energy_j; }), 1, 1),
                 with_target ? std::to_string(found) + "/" + std::to_string(with_target) : "–",
                 pm(stat(ok, [](auto& r) { return double(r.m.false_targets); }), 1, 2),
                 pm(stat(ok, [](auto& r) { return r.m.time_to_detect_s; }), 1, 1),
                 pm(stat(ok, [](auto& r) { return r.m.lidar_height_m; }), 1, 3),
                 pm(stat(ok, [](auto& r) { return r.realtime_factor; }), 1, 2)};
    if (climb)
      row.cells.push_back(pm(stat(ok, [](auto& r) { return r.m.reached_height_m; }), 1, 2));
    out.push_back(row);
  }
  return out;
}

// Energy of each platform relative to the baseline platform, over the (world, trajectory,
// seed) cases both finished: the cost of the excitation.
std::string energy_overhead(const ExperimentSpec& spec, const std::vector<RunResult>& results) {
  std::size_t base = 0;
  while (base < spec.platforms.size() && spec.platforms[base].name != spec.energy_baseline) ++base;
  std::string s = "\n## Energy relative to " + spec.platforms[base].label +
                  "\n\n| platform | energy [%] | paired runs |\n|---|---|---|\n";
  for (std::size_t p = 0; p < spec.platforms.size(); ++p) {
    double e = 0, eb = 0;
    std::size_t n = 0;
    for (const auto& r : results) {
      if (r.job.platform != p || r.m.status != "ok" || r.m.energy_j < 0) continue;
      for (const auto& b : results)
        if (b.job.platform == base && b.job.world == r.job.world &&
            b.job.trajectory == r.job.trajectory && b.job.seed == r.job.seed &&
            b.m.status == "ok" && b.m.energy_j > 0) {
          e += r.m.energy_j, eb += b.m.energy_j, ++n;
        }
    }
    char b[96];
    if (n > 0) std::snprintf(b, sizeof b, "%.1f", 100.0 * e / eb);
    s += "| " + spec.platforms[p].label + " | " + (n > 0 ? std::string(b) : "–") + " | " +
         std::to_string(n) + " |\n";
  }
  return s;
}

// Robust completeness per survey category (labels the world primitives carry).
std::string recall_table(const ExperimentSpec& spec, const std::vector<RunResult>& results) {
  const std::vector<std::string> cats{"floor",     "wall",       "ceiling",
                                      "furniture", "low_object", "target"};
  std::vector<std::string> shown;
  for (const auto& c : cats)
    if (std::any_of(results.begin(), results.end(),
                    [&](const RunResult& r) { return r.m.recall.count(c) > 0; }))
      shown.push_back(c);
  if (shown.empty()) return "";
  std::string s = "\n## Completeness per category [%] (whole reference)\n\n| platform |";
  for (const auto& c : shown) s += " " + c + " |";
  s += "\n|---|";
  for (std::size_t i = 0; i < shown.size(); ++i) s += "---|";
  s += "\n";
  for (std::size_t p = 0; p < spec.platforms.size(); ++p) {
    std::vector<const RunResult*> ok;
    for (const auto& r : results)
      if (r.job.platform == p && r.m.status == "ok") ok.push_back(&r);
    if (ok.empty()) continue;
    s += "| " + spec.platforms[p].label + " |";
    for (const auto& c : shown) {
      const auto cell = pm(stat(ok,
                                [&](const RunResult& r) {
                                  auto it = r.m.recall.find(c);
                                  return it == r.m.recall.end() ? -1.0 : it->second;
                                }),
                           100, 1);
      s.append(" ").append(cell).append(" |");
    }
    s += "\n";
  }
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The detector's side of the runs (runs.csv target_detected, target_error_m, time_to_detect_s,
// false_targets; the metrics score the world's first target): per world and platform, runs
// that confirmed the target and misses, the planar error of the detection, the time to its
// first confirmation, and false alarms = distinct tracks confirmed farther than the detection
// radius from every true target (retracted ones included). Empty when no run scored targets.
std::string ground_target_table(const ExperimentSpec& spec, const std::vector<RunResult>& results) {
  auto scored = [](const RunResult& r) {
    return r.m.status == "ok" && (r.m.target_detected >= 0 || r.m.false_targets >= 0);
  };
  if (std::none_of(results.begin(), results.end(), scored)) return "";
  std::string s =
      "\n## Ground targets\n\nPer world and platform over the successful runs: target confirmed "
      "(misses), planar localisation error of the detection, time from the start to its first "
      "confirmation, and false alarms (distinct tracks confirmed farther than " +
      util::fixed(spec.metrics.detection_radius, 2) +
      " m from every true target, retracted ones included).\n\n| world | platform | found | "
      "misses | error [m] | time to detect [s] | false alarms | runs with false alarms "
      "|\n|---|---|---|---|---|---|---|---|\n";
  std::size_t all_runs = 0, all_target = 0, all_found = 0, all_false = 0, all_false_runs = 0;
  std::vector<double> all_err, all_time;
  for (std::size_t w = 0; w < spec.worlds.size(); ++w)
    for (std::size_t p = 0; p < spec.platforms.size(); ++p) {
      std::vector<const RunResult*> runs, found;
      std::size_t with_target = 0, false_alarms = 0, false_runs = 0;
      for (const auto& r : results) {
        if (r.job.world != w || r.job.platform != p || !scored(r)) continue;
        runs.push_back(&r);
        if (r.m.target_detected >= 0) ++with_target;
        if (r.m.target_detected > 0) found.push_back(&r);
        if (r.m.false_targets > 0) false_alarms += r.m.false_targets, ++false_runs;
      }
      if (runs.empty()) continue;
      std::string times = "–";
      if (!found.empty()) {
        const auto t = stat(found, [](auto& r) { return r.m.time_to_detect_s; });
        double lo = 1e300, hi = -1e300;
        for (const auto* r : found) {
          lo = std::min(lo, r->m.time_to_detect_s), hi = std::max(hi, r->m.time_to_detect_s);
          all_err.push_back(r->m.target_error_m), all_time.push_back(r->m.time_to_detect_s);
        }
        times = pm(t, 1, 1) + " (" + util::fixed(lo, 1) + "–" + util::fixed(hi, 1) + ")";
      }
      s += "| " + spec.worlds[w].label + " | " + spec.platforms[p].label + " | " +
           (with_target ? std::to_string(found.size()) + "/" + std::to_string(with_target) : "–") +
           " | " + (with_target ? std::to_string(with_target - found.size()) : "–") + " | " +
           pm(stat(found, [](auto& r) { return r.m.target_error_m; }), 1, 3) + " | " + times +
           " | " + std::to_string(false_alarms) + " | " + std::to_string(false_runs) + "/" +
           std::to_string(runs.size()) + " |\n";
      all_runs += runs.size(), all_target += with_target, all_found += found.size();
      all_false += false_alarms, all_false_runs += false_runs;
    }
  s += "\nOver all " + std::to_string(all_runs) + " runs: target confirmed in " +
       std::to_string(all_found) + " of " + std::to_string(all_target) + " runs with a target";
  if (all_target > 0)
    s += " (" + util::fixed(100.0 * double(all_found) / double(all_target), 0) + " %)";
  if (!all_err.empty())
    s += "; localisation error median " + util::fixed(median(all_err), 3) + " m (max " +
         util::fixed(*std::max_element(all_err.begin(), all_err.end()), 3) +
         " m); time to detect median " + util::fixed(median(all_time), 1) + " s";
  s += "; " + std::to_string(all_false) + " false alarms in " + std::to_string(all_false_runs) +
       " of " + std::to_string(all_runs) + " runs.\n";
  return s;
}

// What a run costs: CPU seconds per run and simulated seconds per CPU second, per platform
// (wall-clock realtime factors depend on how loaded the machine is; CPU time much less).
std::string cost_table(const ExperimentSpec& spec, const std::vector<RunResult>& results) {
  std::string s =
      "\n## Cost per run\n\n| platform | CPU s per run | sim s per CPU s | sim s per wall s "
      "|\n|---|---|---|---|\n";
  for (std::size_t p = 0; p < spec.platforms.size(); ++p) {
    std::vector<const RunResult*> runs;
    for (const auto& r : results)
      if (r.job.platform == p && r.cpu_s > 0) runs.push_back(&r);
    if (runs.empty()) continue;
    s += "| " + spec.platforms[p].label + " | " +
         pm(stat(runs, [](auto& r) { return r.cpu_s; }), 1, 1) + " | " +
         pm(stat(runs, [](auto& r) { return r.m.duration_s / r.cpu_s; }), 1, 2) + " | " +
         pm(stat(runs, [](auto& r) { return r.realtime_factor; }), 1, 2) + " |\n";
  }
  return s;
}

// Where the CPU goes, per world: medians over the runs of the process's CPU, its sim seconds per
// CPU second, and each component's CPU from the runs' profile.csv (components by total, largest
// first; those under 1 % of all components' CPU are left to "rest" = process minus the columns:
// start-up, DDS and executor threads, shutdown, small components).
std::string component_cpu_table(const ExperimentSpec& spec, const std::vector<RunResult>& results) {
  std::map<std::string, double> total;
  double all = 0.0;
  for (const auto& r : results)
    for (const auto& [name, cpu] : r.component_cpu_s) total[name] += cpu, all += cpu;
  if (total.empty()) return "";
  std::vector<std::string> names;
  for (const auto& kv : total)
    if (kv.second >= 0.01 * all) names.push_back(kv.first);
  std::stable_sort(names.begin(), names.end(),
                   [&](const auto& a, const auto& b) { return total[a] > total[b]; });
  // Appended piecewise: GCC 12 warns a false -Wrestrict on `"literal" + std::string&&`.
  std::string s =
      "\n## CPU per component\n\nMedian over the runs of each world (profile.csv in each run "
      "directory; CPU seconds per run; rest = process minus the columns: start-up, DDS and "
      "executor threads, shutdown, components under 1 % of the total).\n\n"
      "| world | runs | sim s per CPU s | process CPU s |";
  const auto cell = [&s](const std::string& v) { s.append(" ").append(v).append(" |"); };
  for (const auto& n : names) cell(n);
  cell("rest");
  s += "\n|---|---|---|---|";
  for (std::size_t i = 0; i <= names.size(); ++i) s += "---|";
  s += "\n";
  for (std::size_t w = 0; w < spec.worlds.size(); ++w) {
    std::vector<const RunResult*> runs;
    for (const auto& r : results)
      if (r.job.world == w && r.cpu_s > 0 && !r.component_cpu_s.empty()) runs.push_back(&r);
    if (runs.empty()) continue;
    const auto med = [&](const std::function<double(const RunResult&)>& f) {
      std::vector<double> v;
      for (const auto* r : runs) v.push_back(f(*r));
      return util::fixed(median(v), 2);
    };
    s.append("| ").append(spec.worlds[w].label).append(" |");
    cell(std::to_string(runs.size()));
    cell(med([](auto& r) { return r.m.duration_s / r.cpu_s; }));
    cell(med([](auto& r) { return r.cpu_s; }));
    for (const auto& n : names)
      cell(med([&](auto& r) {
        auto it = r.component_cpu_s.find(n);
        return it == r.component_cpu_s.end() ? 0.0 : it->second;
      }));
    cell(med([&](auto& r) {
      double c = 0;
      for (const auto& n : names)
        if (auto it = r.component_cpu_s.find(n); it != r.component_cpu_s.end()) c += it->second;
      return r.cpu_s - c;
    }));
    s += "\n";
  }
  return s;
}

}  // namespace

std::string summary_markdown(const ExperimentSpec& spec, const std::vector<RunResult>& results,
                             std::size_t planned, const std::vector<std::string>& plots,
                             bool interrupted) {
  std::size_t failed = 0;
  for (const auto& r : results) failed += r.m.status != "ok";
  std::string s = "# Experiment `" + spec.name + "`\n\n";
  if (!spec.description.empty()) s += spec.description + "\n\n";
  char b[256];
  std::snprintf(b, sizeof b,
                "%zu of %zu planned runs finished, %zu failed%s. Simulated %.0f s per run; seeds:",
                results.size(), planned, failed, interrupted ? " (INTERRUPTED)" : "",
                spec.duration_s);
  s += b;
  for (auto seed : spec.seeds) s.append(" ").append(std::to_string(seed));
  std::snprintf(b, sizeof b,
                ". Map resolution %.2f m. Values: mean ± std over the successful runs.\n\n",
                spec.reference.resolution);
  s += b;
  if (spec.reference.enabled) {
    std::snprintf(
        b, sizeof b, "%.3g",
        spec.reference.tolerance >= 0 ? spec.reference.tolerance : spec.reference.resolution);
    s += "Completeness: share of the survey's " + fmt_res(spec.reference.resolution) +
         " voxels with a map voxel centre within " + b +
         " m (robust; *exact* = voxel-key intersection); " +
         "precision: share of map voxels within that distance of the survey; near-ground: 0–0.3 m "
         "above the " +
         "local floor. ROI (declared in the experiment file): ";
    std::string rois;
    for (const auto& w : spec.worlds) {
      const std::string d = w.roi.describe();
      if (rois.find(d) == std::string::npos) rois += (rois.empty() ? "" : "; ") + d;
    }
    s += rois + ".\n\n";
  }
  const auto kHeads = heads(results);
  s += "| platform |";
  for (const auto& h : kHeads) s += " " + h + " |";
  s += "\n|---|";
  for (std::size_t i = 0; i < kHeads.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : rows(spec, results)) {
    s += "| " + r.label + " |";
    for (const auto& c : r.cells) s += " " + c + " |";
    s += "\n";
  }
  // Completeness per world: the headline number, broken down.
  if (spec.worlds.size() > 1) {
    s += "\n## Completeness by world [%] (whole / ROI)\n\n| platform |";
    for (const auto& w : spec.worlds) s += " " + w.label + " |";
    s += "\n|---|";
    for (std::size_t i = 0; i < spec.worlds.size(); ++i) s += "---|";
    s += "\n";
    for (std::size_t p = 0; p < spec.platforms.size(); ++p) {
      s += "| " + spec.platforms[p].label + " |";
      for (std::size_t w = 0; w < spec.worlds.size(); ++w) {
        std::vector<const RunResult*> ok;
        for (const auto& r : results)
          if (r.job.platform == p && r.job.world == w && r.m.status == "ok") ok.push_back(&r);
        s.append(" ").append(pm(stat(ok, [](auto& r) { return r.m.completeness; }), 100, 1));
        s.append(" / ")
            .append(pm(stat(ok, [](auto& r) { return r.m.completeness_roi; }), 100, 1))
            .append(" |");
      }
      s += "\n";
    }
  }
  s += recall_table(spec, results);
  s += ground_target_table(spec, results);
  if (failed > 0) {
    s += "\n## Failed runs\n\n";
    for (const auto& r : results)
      if (r.m.status != "ok")
        s += "- `" + r.job.id + "` (" + r.m.status + "): " + r.m.reason + "\n";
  }
  if (!spec.energy_baseline.empty()) s += energy_overhead(spec, results);
  s += cost_table(spec, results);
  s += component_cpu_table(spec, results);
  if (!plots.empty()) {
    s += "\n## Plots\n\n";
    for (const auto& p : plots) s += "![" + p + "](" + p + ")\n";
  }
  return s;
}

std::string summary_table(const ExperimentSpec& spec, const std::vector<RunResult>& results) {
  const auto rs = rows(spec, results);
  const auto kHeads = heads(results);
  std::vector<std::size_t> w(kHeads.size() + 1, 8);
  w[0] = 8;
  for (const auto& r : rs) w[0] = std::max(w[0], r.label.size());
  // Column widths in characters ("±" and "–" are one column but several bytes).
  auto len = [](const std::string& t) {
    std::size_t n = 0;
    for (unsigned char c : t) n += (c & 0xC0) != 0x80;
    return n;
  };
  for (std::size_t i = 0; i < kHeads.size(); ++i) {
    w[i + 1] = len(kHeads[i]);
    for (const auto& r : rs) w[i + 1] = std::max(w[i + 1], len(r.cells[i]));
  }
  auto pad = [&](const std::string& t, std::size_t n) {
    return t + std::string(n > len(t) ? n - len(t) : 0, ' ');
  };
  std::string s = pad("platform", w[0]);
  for (std::size_t i = 0; i < kHeads.size(); ++i) s += "  " + pad(kHeads[i], w[i + 1]);
  s += "\n";
  for (const auto& r : rs) {
    s += pad(r.label, w[0]);
    for (std::size_t i = 0; i < r.cells.size(); ++i) s += "  " + pad(r.cells[i], w[i + 1]);
    s += "\n";
  }
  return s;
}

}  // namespace peral::experiment
