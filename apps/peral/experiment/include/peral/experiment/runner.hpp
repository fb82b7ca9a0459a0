#pragma once
// Runs an experiment: each run is a separate `peral run <host.yaml> --for D` child process
// (own process group, DDS off), up to `jobs` at a time, with progress and ETA. Results are
// rewritten atomically after every finished run, so an interrupt keeps them.
#include <string>
#include <vector>

#include "peral/experiment/run_result.hpp"

namespace peral::experiment {

struct RunnerOptions {
  std::string out_dir;               ///< results directory (created)
  int jobs{0};                       ///< parallel runs; 0 = number of cores
  std::string peral_exe;             ///< the `peral` executable for child runs
  std::string filter;                ///< run only jobs whose id contains these parts
  bool dry_run{false};               ///< write host configs, run nothing
  bool plots{true};
  int progress{-1};                  ///< -1 auto (TTY), 0 plain lines, 1 bar
};

struct ExperimentOutcome {
  std::vector<RunResult> results;    ///< in job order
  std::size_t planned{0};
  std::size_t failed{0};
  bool interrupted{false};
  std::string summary_table;         ///< for the terminal
};

/// Run `spec`; throws ExperimentError only for setup problems (bad out dir, no executable).
ExperimentOutcome run_experiment(const ExperimentSpec& spec, const RunnerOptions& opts);

}  // namespace peral::experiment
