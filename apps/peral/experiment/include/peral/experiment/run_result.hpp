#pragma once
// The outcome of one run as runs.csv records it.
#include <map>
#include <string>
#include <vector>

#include "peral/experiment/job.hpp"
#include "peral/metrics/run_metrics.hpp"

namespace peral::experiment {

struct RunResult {
  Job job;
  std::string world, platform, trajectory;  ///< names
  metrics::RunMetrics m;                    ///< status/reason here are the final verdict
  double wall_s{0.0};                       ///< [s] wall-clock time of the run
  double realtime_factor{0.0};              ///< simulated / wall seconds
  double cpu_s{0.0};                        ///< [s] user + system CPU time of the run's process
  std::string run_dir;                      ///< relative to the output directory
  /// [s] CPU per component name, from the run's profile.csv (`host.profile`); empty without one.
  /// Not a runs.csv column: summaries (and merges) read it from the run directory.
  std::map<std::string, double> component_cpu_s;
};

/// The columns of runs.csv, in order: the 15 required ones first, then the extras.
const std::vector<std::string>& runs_csv_columns();
/// The columns that depend on the machine and its load (everything else must reproduce).
const std::vector<std::string>& timing_columns();
/// Header + one row per result (results in job order).
std::string runs_csv(const std::vector<RunResult>& results);
/// Parse runs.csv text back into results (names and values; job indices are the caller's).
/// False with `why` on a malformed file.
bool read_runs_csv(const std::string& text, std::vector<RunResult>& out, std::string* why);
/// The `component` rows of a `peral run --profile` CSV (profile.csv in a run directory): CPU
/// seconds per component instance name. Empty when the file is missing or has no such rows.
std::map<std::string, double> read_profile_cpu(const std::string& path);
/// Parse runs.csv back (for tests and `summary` regeneration): rows as column->text maps.
std::vector<std::vector<std::string>> parse_csv(const std::string& text);

}  // namespace peral::experiment
