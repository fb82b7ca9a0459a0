#include "peral/experiment/runner.hpp"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "peral/experiment/child_env.hpp"
#include "peral/experiment/plots.hpp"
#include "peral/experiment/progress.hpp"
#include "peral/experiment/run_scorer.hpp"
#include "peral/experiment/summary.hpp"
#include "peral/metrics/atomic_file.hpp"
#include "peral/util/process.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace peral::experiment {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_signal(int) {
  g_interrupted = 1;
}

// SIGINT/SIGTERM only set a flag while the runner is active; the old handlers come back after.
class SignalGuard {
 public:
  SignalGuard() {
    g_interrupted = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// Start `args` as a child in its own process group (so a terminal Ctrl-C reaches only the
// runner, which then stops children in order), output to `log`, environment child_environment().
// Returns the pid or -1.
pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  util::SpawnOptions o;
  o.args = args;
  o.env = child_environment(environ);
  o.log = log;
  o.stdin_null = true;
  o.own_group = true;
  o.die_with_parent = true;  // never outlive a killed runner
  return util::spawn_process(o);
}

using util::describe_exit;

// The most telling line of a child's log: the last one mentioning an error, else the last.
std::string log_hint(const std::string& log) {
  std::ifstream in(log);
  std::string line, last, err;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    std::string low = line;
    std::transform(low.begin(), low.end(), low.begin(), ::tolower);
    if (low.find("error") != std::string::npos || low.find("fail") != std::string::npos) err = line;
  }
  std::string s = err.empty() ? last : err;
  if (s.size() > 240) s = s.substr(0, 240) + "...";
  return s;
}

// summary.md, plots and the terminal table from `out.results`.
void write_outputs(const ExperimentSpec& spec, const std::string& out_dir, bool with_plots,
                   ExperimentOutcome& out) {
  out.failed = 0;
  for (const auto& r : out.results) out.failed += r.m.status != "ok";
  std::vector<std::string> plots, notes;
  if (with_plots && !out.results.empty()) plots = make_plots(spec, out.results, out_dir, &notes);
  for (const auto& n : notes) std::fprintf(stderr, "plots: %s\n", n.c_str());
  std::string why;
  if (!metrics::write_file_atomic(
          out_dir + "/summary.md",
          summary_markdown(spec, out.results, out.planned, plots, out.interrupted), &why))
    std::fprintf(stderr, "warning: %s\n", why.c_str());
  out.summary_table = summary_table(spec, out.results);
}

struct Running {
  Job job;
  pid_t pid;
  Clock::time_point start;
  double timeout_s;
};

class Runner {
 public:
  Runner(const ExperimentSpec& spec, const RunnerOptions& o) : spec_(spec), o_(o), scorer_(spec) {}

  ExperimentOutcome run() {
    setup();
    auto jobs = filter_jobs(expand_jobs(spec_), o_.filter);
    if (o_.shards > 1) {
      std::vector<Job> mine;
      for (const auto& j : jobs)
        if (static_cast<int>(j.index % o_.shards) == o_.shard) mine.push_back(j);
      jobs = std::move(mine);
    }
    out_.planned = jobs.size();
    if (jobs.empty())
      throw ExperimentError(
          "no runs match filter '" + o_.filter + "'" +
          (o_.shards > 1 ? " in shard " + std::to_string(o_.shard) + "/" + std::to_string(o_.shards)
                         : ""));
    for (const auto& j : jobs) write_host_config(j);
    if (o_.dry_run) return out_;
    SignalGuard guard;
    build_references(jobs);
    run_jobs(jobs);
    if (g_interrupted) out_.interrupted = true;  // also when stopped while building references
    finish();
    return out_;
  }

 private:
  std::string run_dir(const Job& j) const {
    return (fs::path(o_.out_dir) / "runs" / j.id).string();
  }

  void setup() {
    if (o_.out_dir.empty()) throw ExperimentError("no output directory given (--out DIR)");
    std::error_code ec;
    fs::create_directories(fs::path(o_.out_dir) / "runs", ec);
    if (ec)
      throw ExperimentError("cannot create output directory " + o_.out_dir + ": " + ec.message());
    if (!o_.dry_run && ::access(o_.peral_exe.c_str(), X_OK) != 0)
      throw ExperimentError("peral executable not found or not executable: " + o_.peral_exe);
    fs::copy_file(spec_.file, fs::path(o_.out_dir) / "experiment.yaml",
                  fs::copy_options::overwrite_existing, ec);
    // What `peral experiment merge` needs to put shards back together.
    std::string why;
    const std::string shard =
        "experiment_file: \"" + spec_.file + "\"\nshard: " + std::to_string(o_.shard) +
        "\nshards: " + std::to_string(o_.shards) + "\nfilter: \"" + o_.filter + "\"\n";
    if (!metrics::write_file_atomic(o_.out_dir + "/shard.yaml", shard, &why))
      throw ExperimentError(why);
    jobs_ = o_.jobs > 0 ? o_.jobs : std::max(1u, std::thread::hardware_concurrency());
  }

  std::string reference_file(std::size_t world) const {
    if (!spec_.reference.enabled) return "";
    char res[32];
    std::snprintf(res, sizeof res, "%g", spec_.reference.resolution);
    return (fs::absolute(fs::path(o_.out_dir)) / "references" /
            (spec_.worlds[world].name + "_" + res + "." + spec_.reference.extension))
        .string();
  }

  // Where `peral world reference` writes before the rename: same directory, ".part" stem.
  std::string part_file(const std::string& ref) const {
    fs::path p(ref);
    return (p.parent_path() / (p.stem().string() + ".part" + p.extension().string())).string();
  }

  void write_host_config(const Job& j) {
    const std::string dir = run_dir(j);
    fs::create_directories(dir);
    fs::remove(fs::path(dir) / "metrics.yaml");  // never pick up a previous invocation's result
    YAML::Emitter e;
    e << make_host_config(spec_, j, fs::absolute(dir).string(), reference_file(j.world));
    std::string why;
    if (!metrics::write_file_atomic(dir + "/host.yaml", std::string(e.c_str()) + "\n", &why))
      throw ExperimentError(why);
  }

  // Reference maps, one per world, cached across invocations in out/references.
  void build_references(const std::vector<Job>& jobs) {
    if (!spec_.reference.enabled) return;
    fs::create_directories(fs::path(o_.out_dir) / "references");
    std::vector<std::size_t> todo;
    for (const auto& j : jobs)
      if (std::find(todo.begin(), todo.end(), j.world) == todo.end() &&
          !fs::exists(reference_file(j.world)))
        todo.push_back(j.world);
    std::map<pid_t, std::size_t> running;
    std::size_t next = 0;
    while ((next < todo.size() || !running.empty()) && !g_interrupted) {
      while (next < todo.size() && running.size() < jobs_) {
        const std::size_t w = todo[next++];
        const std::string ref = reference_file(w), tmp = part_file(ref);
        std::vector<std::string> args{o_.peral_exe,         "world", "reference",
                                      spec_.worlds[w].file, "--out", tmp};
        for (auto a : spec_.reference.args) {
          YAML::Node n(a);
          char res[32];
          std::snprintf(res, sizeof res, "%g", spec_.reference.resolution);
          substitute(n, {{"resolution", res},
                         {"world", spec_.worlds[w].name},
                         {"world_file", spec_.worlds[w].file}});
          args.push_back(n.as<std::string>());
        }
        std::fprintf(stderr, "building reference map for world %s -> %s\n",
                     spec_.worlds[w].name.c_str(),
                     fs::relative(ref, fs::absolute(o_.out_dir)).c_str());
        running[spawn(args, ref + ".log")] = w;
      }
      int st = 0;
      const pid_t pid = ::waitpid(-1, &st, WNOHANG);
      if (pid <= 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      const std::size_t w = running[pid];
      running.erase(pid);
      const std::string ref = reference_file(w), tmp = part_file(ref);
      std::error_code ec;
      if (WIFEXITED(st) && WEXITSTATUS(st) == 0 && fs::exists(tmp)) {
        fs::rename(tmp, ref, ec);
        // `peral world reference` also writes the survey as an octree beside the PCD.
        const fs::path tmp_bt = fs::path(tmp).replace_extension(".bt");
        if (fs::exists(tmp_bt)) fs::rename(tmp_bt, fs::path(ref).replace_extension(".bt"), ec);
      }
      if (!fs::exists(ref))
        ref_error_[w] = "reference map for world " + spec_.worlds[w].name + " failed (" +
                        describe_exit(st) + "): " + log_hint(ref + ".log");
    }
    for (const auto& [pid, w] : running) ::kill(-pid, SIGTERM), ::waitpid(pid, nullptr, 0);
  }

  void run_jobs(const std::vector<Job>& jobs) {
    double work = 0;
    for (const auto& j : jobs) work += j.duration_s;
    const bool bar = o_.progress < 0 ? ::isatty(::fileno(stderr)) : o_.progress == 1;
    Progress progress(jobs.size(), work, bar);
    std::vector<Running> running;
    std::size_t next = 0;
    auto last_tick = Clock::now() - std::chrono::seconds(1);
    while ((next < jobs.size() || !running.empty()) && !g_interrupted) {
      while (next < jobs.size() && running.size() < jobs_) {
        const Job& j = jobs[next++];
        if (auto it = ref_error_.find(j.world); it != ref_error_.end()) {
          record(j, failed(j, it->second), 0.0, progress);
          continue;
        }
        char dur[32];
        std::snprintf(dur, sizeof dur, "%g", j.duration_s);
        const std::string dir = run_dir(j);
        const pid_t pid =
            spawn({o_.peral_exe, "run", dir + "/host.yaml", "--for", dur, "--fast-exit"},
                  dir + "/log.txt");
        const double timeout = spec_.timeout_s > 0 ? spec_.timeout_s : 60.0 + 10.0 * j.duration_s;
        running.push_back({j, pid, Clock::now(), timeout});
      }
      bool reaped = false;
      for (auto it = running.begin(); it != running.end();) {
        int st = 0;
        struct rusage ru {};
        const double wall = std::chrono::duration<double>(Clock::now() - it->start).count();
        const pid_t r = ::wait4(it->pid, &st, WNOHANG, &ru);
        if (r == it->pid) {
          RunResult res = verdict(it->job, st, wall, "");
          res.cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                      1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
          record(it->job, res, wall, progress);
        } else if (wall > it->timeout_s) {
          ::kill(-it->pid, SIGKILL);
          ::waitpid(it->pid, &st, 0);
          record(it->job,
                 verdict(it->job, st, wall,
                         "timeout after " + Progress::format_duration(wall) + " wall"),
                 wall, progress);
        } else {
          ++it;
          continue;
        }
        it = running.erase(it);
        reaped = true;
      }
      if (Clock::now() - last_tick > std::chrono::milliseconds(500)) {
        progress.tick(running.size());
        last_tick = Clock::now();
      }
      if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (g_interrupted) {
      out_.interrupted = true;
      stop_children(running, progress);
    }
    progress.done();
  }

  // Interrupt: ask running children to stop (they flush), then force; mark them interrupted.
  void stop_children(std::vector<Running>& running, Progress& progress) {
    for (auto& r : running) ::kill(-r.pid, SIGTERM);
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    for (auto& r : running) {
      int st = 0;
      while (::waitpid(r.pid, &st, WNOHANG) == 0) {
        if (Clock::now() > deadline) {
          ::kill(-r.pid, SIGKILL);
          ::waitpid(r.pid, &st, 0);
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      RunResult res = failed(r.job, "interrupted by user");
      res.m.status = "interrupted";
      record(r.job, res, std::chrono::duration<double>(Clock::now() - r.start).count(), progress);
    }
    running.clear();
  }

  RunResult failed(const Job& j, const std::string& reason) const {
    RunResult r = base(j);
    r.m.status = "failed";
    r.m.reason = reason;
    return r;
  }

  RunResult base(const Job& j) const {
    RunResult r;
    r.job = j;
    r.world = spec_.worlds[j.world].name;
    r.platform = spec_.platforms[j.platform].name;
    r.trajectory = spec_.trajectories[j.trajectory].name;
    r.run_dir = "runs/" + j.id;
    return r;
  }

  // Final status: the child's exit and the metrics file it (should have) written.
  RunResult verdict(const Job& j, int status, double wall, const std::string& forced) {
    RunResult r = base(j);
    const std::string dir = run_dir(j);
    std::string text, why;
    const bool have =
        metrics::read_file(dir + "/metrics.yaml", text) && metrics::from_yaml(text, r.m, &why);
    r.component_cpu_s = read_profile_cpu(dir + "/profile.csv");
    const bool exit_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!forced.empty()) {
      r.m.status = "failed";
      r.m.reason = forced;
    } else if (!exit_ok) {
      const std::string metric_reason = have && r.m.status != "ok" ? r.m.reason + "; " : "";
      r.m.status = "failed";
      const std::string hint = log_hint(dir + "/log.txt");
      r.m.reason =
          metric_reason + "peral run " + describe_exit(status) + (hint.empty() ? "" : ": " + hint);
    } else if (!have) {
      r.m.status = "failed";
      r.m.reason = "no metrics.yaml written" + (why.empty() ? "" : " (" + why + ")") + ": " +
                   log_hint(dir + "/log.txt");
    }
    // The map is scored here, after the run: nothing in the robot's process reads the reference.
    if (have && spec_.reference.enabled && r.m.status == "ok") {
      std::string score_why;
      if (!scorer_.score(j, dir, reference_file(j.world), r.m, &score_why)) {
        r.m.status = "failed";
        r.m.reason = "map score: " + score_why;
      }
    }
    r.wall_s = wall;
    r.realtime_factor = wall > 0 && r.m.duration_s > 0 ? r.m.duration_s / wall : 0.0;
    return r;
  }

  void record(const Job& j, RunResult r, double wall, Progress& progress) {
    r.wall_s = wall;
    progress.finished(j.id, r.m.status, wall, j.duration_s, r.realtime_factor);
    results_.push_back(std::move(r));
    std::sort(results_.begin(), results_.end(),
              [](const auto& a, const auto& b) { return a.job.index < b.job.index; });
    write_csv();
  }

  void write_csv() {
    std::string why;
    if (!metrics::write_file_atomic(o_.out_dir + "/runs.csv", runs_csv(results_), &why))
      std::fprintf(stderr, "warning: %s\n", why.c_str());
  }

  void finish() {
    out_.results = results_;
    write_outputs(spec_, o_.out_dir, o_.plots, out_);
  }

  const ExperimentSpec& spec_;
  RunnerOptions o_;
  std::size_t jobs_{1};
  std::map<std::size_t, std::string> ref_error_;
  RunScorer scorer_;
  std::vector<RunResult> results_;
  ExperimentOutcome out_;
};

}  // namespace

ExperimentOutcome run_experiment(const ExperimentSpec& spec, const RunnerOptions& opts) {
  return Runner(spec, opts).run();
}

std::pair<int, int> parse_shard(const std::string& text) {
  int k = -1, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &k, &slash, &n, &extra) != 3 || slash != '/' || n < 1 ||
      k < 0 || k >= n)
    throw ExperimentError("--shard '" + text + "': expected K/N with 0 <= K < N (e.g. 0/4 .. 3/4)");
  return {k, n};
}

ExperimentOutcome merge_experiment(const std::string& out_dir,
                                   const std::vector<std::string>& shard_dirs, bool plots) {
  if (shard_dirs.empty()) throw ExperimentError("merge: no shard directories given");
  std::string file, filter;
  int shards = 0;
  for (const auto& d : shard_dirs) {
    YAML::Node n;
    try {
      n = YAML::LoadFile(d + "/shard.yaml");
    } catch (const YAML::Exception& e) {
      throw ExperimentError("merge: " + d + "/shard.yaml: " + e.what() +
                            " (not an experiment output directory?)");
    }
    const auto f = n["experiment_file"].as<std::string>(""), fl = n["filter"].as<std::string>("");
    if (file.empty()) file = f, filter = fl, shards = n["shards"].as<int>(1);
    if (f != file || fl != filter)
      throw ExperimentError("merge: " + d + " ran " + f + " (filter '" + fl + "'), " +
                            shard_dirs.front() + " ran " + file + " (filter '" + filter + "')");
  }
  const auto spec = load_experiment(file);
  const auto planned = filter_jobs(expand_jobs(spec), filter);
  std::map<std::string, Job> by_id;
  for (const auto& j : planned) by_id[j.id] = j;
  ExperimentOutcome out;
  out.planned = planned.size();
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "runs", ec);
  if (ec) throw ExperimentError("merge: cannot create " + out_dir + ": " + ec.message());
  std::map<std::string, std::string> seen;  // id -> shard dir
  for (const auto& d : shard_dirs) {
    std::string text, why;
    std::vector<RunResult> rows;
    if (!metrics::read_file(d + "/runs.csv", text) || !read_runs_csv(text, rows, &why))
      throw ExperimentError("merge: " + d + "/runs.csv: " + (why.empty() ? "cannot read" : why));
    for (auto& r : rows) {
      const std::string id =
          r.world + "/" + r.platform + "/" + r.trajectory + "/s" + std::to_string(r.job.seed);
      auto it = by_id.find(id);
      if (it == by_id.end())
        throw ExperimentError("merge: " + d + " has run " + id + ", which " + file +
                              " does not plan");
      if (auto s = seen.find(id); s != seen.end())
        throw ExperimentError("merge: run " + id + " is in both " + s->second + " and " + d);
      seen[id] = d;
      r.job = it->second;
      if (!r.run_dir.empty() && fs::exists(fs::path(d) / r.run_dir)) {
        fs::create_directories(fs::path(out_dir) / r.run_dir, ec);
        fs::copy(fs::path(d) / r.run_dir, fs::path(out_dir) / r.run_dir,
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
        if (ec)
          throw ExperimentError("merge: copying " + (fs::path(d) / r.run_dir).string() + ": " +
                                ec.message());
        r.component_cpu_s =
            read_profile_cpu((fs::path(out_dir) / r.run_dir / "profile.csv").string());
      }
      out.results.push_back(std::move(r));
    }
    if (fs::exists(fs::path(d) / "references"))
      fs::copy(fs::path(d) / "references", fs::path(out_dir) / "references",
               fs::copy_options::recursive | fs::copy_options::skip_existing, ec);
  }
  std::sort(out.results.begin(), out.results.end(),
            [](const auto& a, const auto& b) { return a.job.index < b.job.index; });
  std::string why;
  if (!metrics::write_file_atomic(out_dir + "/runs.csv", runs_csv(out.results), &why))
    throw ExperimentError(why);
  const std::string shard = "experiment_file: \"" + file + "\"\nshard: 0\nshards: 1\nfilter: \"" +
                            filter + "\"\nmerged_from: " + std::to_string(shard_dirs.size()) + "\n";
  metrics::write_file_atomic(out_dir + "/shard.yaml", shard, &why);
  if (seen.size() < planned.size())
    std::fprintf(stderr, "merge: %zu of %zu planned runs present (%d shards expected)\n",
                 seen.size(), planned.size(), shards);
  write_outputs(spec, out_dir, plots, out);
  return out;
}

}  // namespace peral::experiment
