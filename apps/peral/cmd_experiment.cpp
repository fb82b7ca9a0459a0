// experiment: run a YAML-defined matrix of simulated runs and write runs.csv, summary.md, plots.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <tuple>

#include "commands.hpp"
#include "peral/experiment/experiment_spec.hpp"
#include "peral/experiment/job.hpp"
#include "peral/experiment/runner.hpp"

namespace peral::cli {
namespace {

struct ExperimentArgs {
  std::string file;
  std::string out;
  int jobs{0};
  std::string filter;
  bool dry_run{false};
  bool list{false};
  bool no_plots{false};
  bool plain{false};
  std::string shard;
  std::vector<std::string> merge;  ///< merge: OUT DIR...
};

std::string self_exe() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("peral") : p.string();
}

int run_experiment_cmd(const ExperimentArgs& a) {
  try {
    const auto spec = experiment::load_experiment(a.file);
    if (a.list) {
      const auto shard =
          a.shard.empty() ? std::pair<int, int>{0, 1} : experiment::parse_shard(a.shard);
      for (const auto& j : experiment::filter_jobs(experiment::expand_jobs(spec), a.filter))
        if (static_cast<int>(j.index % shard.second) == shard.first)
          std::cout << j.id << "  (" << j.duration_s << " s)\n";
      return 0;
    }
    if (a.out.empty()) {
      std::cerr << "error: --out DIR is required\n";
      return 2;
    }
    experiment::RunnerOptions o;
    o.out_dir = a.out;
    o.jobs = a.jobs;
    o.peral_exe = self_exe();
    o.filter = a.filter;
    if (!a.shard.empty()) std::tie(o.shard, o.shards) = experiment::parse_shard(a.shard);
    o.dry_run = a.dry_run;
    o.plots = !a.no_plots;
    if (a.plain) o.progress = 0;
    const auto r = experiment::run_experiment(spec, o);
    if (a.dry_run) {
      std::cout << "wrote " << r.planned << " host configs under " << a.out << "/runs/\n";
      return 0;
    }
    std::cout << "\n"
              << r.summary_table << "\n"
              << r.results.size() << "/" << r.planned << " runs, " << r.failed << " failed"
              << (r.interrupted ? " (interrupted)" : "") << ". Results: " << a.out << "/runs.csv, "
              << a.out << "/summary.md\n";
    if (r.interrupted) return 130;
    return r.failed == r.results.size() && !r.results.empty() ? 1 : 0;
  } catch (const experiment::ExperimentError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

int merge_cmd(const ExperimentArgs& a) {
  try {
    const std::string out = a.merge.front();
    const std::vector<std::string> dirs(a.merge.begin() + 1, a.merge.end());
    const auto r = experiment::merge_experiment(out, dirs, !a.no_plots);
    std::cout << r.summary_table << "\n"
              << r.results.size() << "/" << r.planned << " runs from " << dirs.size() << " shards, "
              << r.failed << " failed. Results: " << out << "/runs.csv, " << out << "/summary.md\n";
    return r.results.size() == r.planned ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}

void add_experiment_command(CLI::App& app, Exit& exit) {
  static ExperimentArgs a;
  auto* c = app.add_subcommand("experiment",
                               "Run an experiment matrix (config/experiments/*.yaml) in parallel");
  auto* m = c->add_subcommand("merge", "Combine shard outputs: peral experiment merge OUT DIR...");
  m->add_option("out_and_dirs", a.merge, "Output directory, then the shard output directories")
      ->required()
      ->expected(2, -1);
  m->add_flag("--no-plots", a.no_plots, "Skip the PNG plots");
  m->callback([&exit] { exit.code = merge_cmd(a); });
  c->add_option("file", a.file, "Experiment YAML (required unless merging)");
  c->add_option("--shard", a.shard,
                "Run only slice K of N (K/N, 0 <= K < N; runs with index % N == K)");
  c->add_option("--out", a.out, "Output directory (runs.csv, summary.md, plots/, runs/)");
  c->add_option("--jobs,-j", a.jobs, "Parallel runs (default: number of cores)");
  c->add_option("--filter", a.filter,
                "Only runs whose id (world/platform/trajectory/sSEED) contains all of A,B,...");
  c->add_flag("--dry-run", a.dry_run, "Write the per-run host configs, run nothing");
  c->add_flag("--list", a.list, "List the runs and exit");
  c->add_flag("--no-plots", a.no_plots, "Skip the PNG plots");
  c->add_flag("--plain", a.plain, "Plain progress lines even on a terminal");
  c->callback([&exit, c, m] {
    if (c->got_subcommand(m)) return;
    if (a.file.empty()) {
      std::cerr
          << "error: an experiment FILE is required (or: peral experiment merge OUT DIR...)\n";
      exit.code = 2;
      return;
    }
    exit.code = run_experiment_cmd(a);
  });
}

}  // namespace
PERAL_CLI_COMMAND(add_experiment_command)
}  // namespace peral::cli
