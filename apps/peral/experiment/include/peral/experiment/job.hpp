#pragma once
// One run of the matrix, and the expansion of a spec into its runs (world-major order, the
// order of runs.csv).
#include <cstdint>
#include <string>
#include <vector>

#include "peral/experiment/experiment_spec.hpp"

namespace peral::experiment {

struct Job {
  std::size_t index{0};
  std::size_t world{0}, platform{0}, trajectory{0};  ///< indices into the spec
  std::uint64_t seed{1};
  double duration_s{0.0};
  std::string id;  ///< "lab/peral_fixed/figure8/s1", also the run directory below runs/
};

std::vector<Job> expand_jobs(const ExperimentSpec& spec);
/// Keep jobs whose id contains every comma-separated part of `filter` (empty = all).
std::vector<Job> filter_jobs(const std::vector<Job>& jobs, const std::string& filter);

/// The host config for one job: the stack template with ${...} placeholders filled,
/// overrides applied (world, then platform, then trajectory), lockstep clock, no DDS, the
/// job's seed, and a metrics component writing into `run_dir`.
YAML::Node make_host_config(const ExperimentSpec& spec, const Job& job, const std::string& run_dir,
                            const std::string& reference_file);
/// Placeholder substitution in every string scalar of `node` (${key} -> value).
void substitute(YAML::Node& node, const std::vector<std::pair<std::string, std::string>>& vars);

}  // namespace peral::experiment
