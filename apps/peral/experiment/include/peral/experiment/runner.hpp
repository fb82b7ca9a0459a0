#pragma once
// Runs an experiment: each run is a separate `peral run <host.yaml> --for D` child process
// (own process group, DDS off), up to `jobs` at a time, with progress and ETA. Results are
// rewritten atomically after every finished run, so an interrupt keeps them.
#include <string>
#include <vector>

#include "peral/experiment/run_result.hpp"

namespace peral::experiment {

struct RunnerOptions {
  std::string out_dir;      ///< results directory (created)
  int jobs{0};              ///< parallel runs; 0 = number of cores
  std::string peral_exe;    ///< the `peral` executable for child runs
  std::string filter;       ///< run only jobs whose id contains these parts
  int shard{0}, shards{1};  ///< run only jobs with index % shards == shard (0-based)
  bool dry_run{false};      ///< write host configs, run nothing
  bool plots{true};
  int progress{-1};  ///< -1 auto (TTY), 0 plain lines, 1 bar
};

struct ExperimentOutcome {
  std::vector<RunResult> results;  ///< in job order
  std::size_t planned{0};
  std::size_t failed{0};
  bool interrupted{false};
  std::string summary_table;  ///< for the terminal
};

/// Run `spec`; throws ExperimentError only for setup problems (bad out dir, no executable).
ExperimentOutcome run_experiment(const ExperimentSpec& spec, const RunnerOptions& opts);

/// Combine the outputs of shard runs (`--shard K/N --out DIR`) into `out_dir`: runs.csv in
/// matrix order, summary.md and plots, run directories copied. All shards must come from the
/// same experiment file; a run present twice is an error. Throws ExperimentError.
ExperimentOutcome merge_experiment(const std::string& out_dir,
                                   const std::vector<std::string>& shard_dirs, bool plots);

/// Parse "K/N" (0 <= K < N); throws ExperimentError naming the value.
std::pair<int, int> parse_shard(const std::string& text);

}  // namespace peral::experiment
