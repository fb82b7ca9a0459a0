#pragma once
// The experiment's figures from the per-run files: trajectory vs reference, tracking error
// along progress, completeness over time, LiDAR pitch over time, top-down maps.
#include <string>
#include <vector>

#include "peral/experiment/run_result.hpp"

namespace peral::experiment {

/// Write PNGs into out_dir/plots/; returns their paths relative to out_dir. Missing inputs
/// skip a plot (reported in `notes`), never throw.
std::vector<std::string> make_plots(const ExperimentSpec& spec,
                                    const std::vector<RunResult>& results,
                                    const std::string& out_dir,
                                    std::vector<std::string>* notes = nullptr);

}  // namespace peral::experiment
