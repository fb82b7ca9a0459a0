#include "peral/experiment/job.hpp"

#include <cmath>
#include <filesystem>
#include <cstdio>
#include <sstream>

namespace peral::experiment {
namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// Deep-merge `over` into `base` (maps merge, everything else replaces; null deletes).
void merge(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const auto key = kv.first.as<std::string>();
    if (kv.second.IsNull()) {
      base.remove(key);
    } else if (kv.second.IsMap() && base[key].IsMap()) {
      merge(base[key], kv.second);
    } else {
      base[key] = YAML::Clone(kv.second);
    }
  }
}

// The survey as an octree: `peral world reference` writes a .bt beside each PCD, holding exactly
// the survey points' voxels at the reference resolution. The mapping loads it in a fraction of the
// PCD's parse time (46 MB for the tactical hall) with the same voxels, so the same results. A
// PCD without one beside it (an older cache, a real survey) is used as it is.
std::string reference_octree(const std::string& pcd) {
  namespace fs = std::filesystem;
  if (pcd.empty()) return pcd;
  const fs::path bt = fs::path(pcd).replace_extension(".bt");
  // Not built yet: the runner builds the PCD and its .bt together before any run starts.
  return fs::exists(bt) || !fs::exists(pcd) ? bt.string() : pcd;
}

YAML::Node find_component(YAML::Node comps, const std::string& name) {
  for (auto c : comps)
    if (c["name"].as<std::string>("") == name) return c;
  return YAML::Node();
}

void apply(YAML::Node& cfg, const YAML::Node& overrides) {
  for (const auto& kv : overrides) {
    const auto comp = kv.first.as<std::string>();
    if (comp == "host") {
      merge(cfg["host"], kv.second);
      continue;
    }
    YAML::Node c = find_component(cfg["components"], comp);
    if (c.IsNull()) continue;  // checked at parse time; `metrics` is added later
    if (!c["params"].IsMap()) c["params"] = YAML::Node(YAML::NodeType::Map);
    merge(c["params"], kv.second);
  }
}

}  // namespace

std::vector<Job> expand_jobs(const ExperimentSpec& spec) {
  std::vector<Job> jobs;
  for (std::size_t w = 0; w < spec.worlds.size(); ++w)
    for (std::size_t t = 0; t < spec.trajectories.size(); ++t)
      for (std::size_t p = 0; p < spec.platforms.size(); ++p)
        for (auto seed : spec.seeds) {
          Job j;
          j.index = jobs.size();
          j.world = w;
          j.platform = p;
          j.trajectory = t;
          j.seed = seed;
          j.duration_s = spec.duration_s;
          j.id = spec.worlds[w].name + "/" + spec.platforms[p].name + "/" +
                 spec.trajectories[t].name + "/s" + std::to_string(seed);
          jobs.push_back(j);
        }
  return jobs;
}

std::vector<Job> filter_jobs(const std::vector<Job>& jobs, const std::string& filter) {
  std::vector<std::string> parts;
  std::stringstream ss(filter);
  for (std::string p; std::getline(ss, p, ',');)
    if (!p.empty()) parts.push_back(p);
  std::vector<Job> out;
  for (const auto& j : jobs) {
    bool keep = true;
    for (const auto& p : parts) keep = keep && j.id.find(p) != std::string::npos;
    if (keep) out.push_back(j);
  }
  return out;
}

void substitute(YAML::Node& node, const std::vector<std::pair<std::string, std::string>>& vars) {
  if (node.IsScalar()) {
    auto s = node.Scalar();
    bool changed = false;
    for (const auto& [k, v] : vars)
      for (auto pos = s.find("${" + k + "}"); pos != std::string::npos;
           pos = s.find("${" + k + "}", pos + v.size())) {
        s.replace(pos, k.size() + 3, v);
        changed = true;
      }
    if (changed) node = s;
  } else if (node.IsMap()) {
    for (auto kv : node) substitute(kv.second, vars);
  } else if (node.IsSequence()) {
    for (auto item : node) substitute(item, vars);
  }
}

YAML::Node make_host_config(const ExperimentSpec& spec, const Job& job, const std::string& run_dir,
                            const std::string& reference_file) {
  const auto& world = spec.worlds[job.world];
  YAML::Node cfg = YAML::Clone(spec.stack);
  auto start = world.start;
  if (auto it = world.starts.find(spec.trajectories[job.trajectory].name); it != world.starts.end())
    start = it->second;
  // Step 1: overrides, most general first.
  apply(cfg, world.overrides);
  apply(cfg, spec.platforms[job.platform].overrides);
  apply(cfg, spec.trajectories[job.trajectory].overrides);
  // Step 2: placeholders (in the template and in override values), wherever params want them.
  substitute(cfg, {{"world_file", world.file},
                   {"world", world.name},
                   {"experiment_dir", std::filesystem::path(spec.file).parent_path().string()},
                   {"platform", spec.platforms[job.platform].name},
                   {"trajectory", spec.trajectories[job.trajectory].name},
                   {"seed", std::to_string(job.seed)},
                   {"run_dir", run_dir},
                   {"reference", reference_file},
                   {"reference_bt", reference_octree(reference_file)},
                   {"resolution", fmt(spec.reference.resolution)},
                   {"duration_s", fmt(job.duration_s)},
                   {"start_x", fmt(start[0])},
                   {"start_y", fmt(start[1])},
                   {"start_yaw_deg", fmt(start[2])},
                   {"start_yaw_rad", fmt(start[2] * M_PI / 180.0)}});
  // Step 3: host settings that make runs deterministic and isolated from each other.
  YAML::Node host = cfg["host"];
  host["name"] = spec.name + "-" + std::to_string(job.index);
  host["clock"] = "sim";
  host["seed"] = job.seed;
  host["dds"] = false;
  host["domain_id"] = static_cast<int>(100 + job.index % 100);
  // Where the run's CPU goes (per component and callback, written at stop): the summary's
  // "CPU per component" table reads it. Costs two clock reads per callback.
  if (!host["profile"]) host["profile"] = run_dir + "/profile.csv";
  // Step 4: the metrics recorder (unless the template brings its own named "metrics").
  YAML::Node m = find_component(cfg["components"], "metrics");
  if (m.IsNull()) {
    m = YAML::Node(YAML::NodeType::Map);
    m["name"] = "metrics";
    m["type"] = "metrics";
    cfg["components"].push_back(m);
    m = find_component(cfg["components"], "metrics");
  }
  YAML::Node p = m["params"];
  p["out_dir"] = run_dir;
  if (!world.target.empty()) {
    p["target"] = world.target;
    p["target"].SetStyle(YAML::EmitterStyle::Flow);
  }
  p["detection_radius"] = spec.metrics.detection_radius;
  p["divergence_ate_m"] = spec.metrics.divergence_ate_m;
  p["sample_rate"] = spec.metrics.sample_rate;
  p["ate_align"] = spec.metrics.ate_align;
  p["require_odometry"] = spec.metrics.require_odometry;
  for (const auto& kv : spec.worlds[job.world].overrides)
    if (kv.first.as<std::string>() == "metrics") merge(p, kv.second);
  for (const auto& kv : spec.platforms[job.platform].overrides)
    if (kv.first.as<std::string>() == "metrics") merge(p, kv.second);
  return cfg;
}

}  // namespace peral::experiment
