#pragma once
// Scores a finished run's map (run_dir/map.bt) against its world's survey reference, after the
// run and outside the robot's process: robust completeness (whole, near-ground, per category),
// precision, the exact-intersection figure, completeness in the declared region of interest,
// and completeness against the disc radius D around the planned path (run_dir/roi_sweep.csv).
#include <map>
#include <memory>
#include <string>

#include "peral/experiment/job.hpp"
#include "peral/mapping/completeness_evaluator.hpp"
#include "peral/metrics/run_metrics.hpp"

namespace peral::experiment {

class RunScorer {
 public:
  explicit RunScorer(const ExperimentSpec& spec) : spec_(spec) {}
  /// Score the run in `run_dir` against `reference_file` (loaded once per world); fills the
  /// score fields of `m`. False with `why` when the map or the reference cannot be read.
  bool score(const Job& job, const std::string& run_dir, const std::string& reference_file,
             metrics::RunMetrics& m, std::string* why);
  /// The radii D of the completeness-vs-D sweep for world `w` (the spec's, or 0.5 m .. room size).
  std::vector<double> sweep_radii(std::size_t w) const;

 private:
  const mapping::CompletenessEvaluator* evaluator(std::size_t world, const std::string& file,
                                                  std::string* why);
  const ExperimentSpec& spec_;
  std::map<std::size_t, std::unique_ptr<mapping::CompletenessEvaluator>> evaluators_;
};

}  // namespace peral::experiment
