#pragma once
// summary.md: a table like the paper's Table I (per platform mean ± std), failures, plots.
#include <string>
#include <vector>

#include "peral/experiment/run_result.hpp"

namespace peral::experiment {

/// Markdown summary; `plots` are file names relative to the output directory.
std::string summary_markdown(const ExperimentSpec& spec, const std::vector<RunResult>& results,
                             std::size_t planned, const std::vector<std::string>& plots,
                             bool interrupted);
/// Plain-text table for the terminal (the same numbers).
std::string summary_table(const ExperimentSpec& spec, const std::vector<RunResult>& results);

}  // namespace peral::experiment
