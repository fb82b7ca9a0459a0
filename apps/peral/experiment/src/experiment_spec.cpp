#include "peral/experiment/experiment_spec.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <fstream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace peral::experiment {
namespace {

// Parsing context: the file name for messages and its directory for relative paths.
struct Parser {
  std::string file;
  fs::path dir;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const {
    const int line = n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
    throw ExperimentError(file + ":" + std::to_string(line) + ": " + msg);
  }

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  }

  void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                  const std::string& where) const {
    if (!map.IsMap()) fail(map, where + " must be a map");
    for (const auto& kv : map) {
      const auto key = kv.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(kv.first, "unknown key '" + key + "' in " + where + " (valid: " + join(allowed) + ")");
    }
  }

  template <class T>
  T get(const YAML::Node& map, const std::string& key, T fallback, const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return fallback;
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, "bad value for '" + key + "' in " + where + ": expected " + type_name<T>());
    }
  }

  template <class T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, double>)
      return "a number";
    else if constexpr (std::is_same_v<T, bool>)
      return "true or false";
    else if constexpr (std::is_same_v<T, std::string>)
      return "a string";
    else
      return "a list";
  }

  std::string path(const YAML::Node& n, const std::string& rel, bool must_exist) const {
    fs::path p(rel);
    if (p.is_relative()) p = dir / p;
    p = p.lexically_normal();
    if (must_exist && !fs::exists(p))
      fail(n, "file not found: " + p.string() + " (relative to " + dir.string() + ")");
    return p.string();
  }

  Variant variant(const YAML::Node& n, const std::vector<std::string>& extra,
                  const std::string& where) const {
    Variant v;
    v.line = n.Mark().line + 1;
    if (n.IsScalar()) {  // shorthand: just a name
      v.name = n.as<std::string>();
      v.label = v.name;
      v.overrides = YAML::Node(YAML::NodeType::Map);
      return v;
    }
    std::vector<std::string> keys{"name", "label", "overrides"};
    keys.insert(keys.end(), extra.begin(), extra.end());
    check_keys(n, keys, where);
    v.name = get<std::string>(n, "name", "", where);
    if (v.name.empty()) fail(n, where + " needs a 'name'");
    if (v.name.find_first_of("/ ,") != std::string::npos)
      fail(n["name"], "name '" + v.name + "' must not contain '/', ',' or spaces");
    v.label = get<std::string>(n, "label", v.name, where);
    v.overrides = n["overrides"] ? YAML::Clone(n["overrides"]) : YAML::Node(YAML::NodeType::Map);
    if (!v.overrides.IsMap())
      fail(n["overrides"],
           "'overrides' in " + where + " must be a map {component: {param: value}}");
    for (const auto& kv : v.overrides)
      if (!kv.second.IsMap())
        fail(kv.second, "override of '" + kv.first.as<std::string>() + "' must be a map of params");
    return v;
  }

  template <class V>
  std::vector<V> list(const YAML::Node& root, const std::string& key,
                      const std::function<V(const YAML::Node&)>& f) const {
    const YAML::Node n = root[key];
    if (!n.IsDefined()) fail(root, "missing '" + key + "' (a list)");
    if (!n.IsSequence() || n.size() == 0) fail(n, "'" + key + "' must be a non-empty list");
    std::vector<V> out;
    std::set<std::string> names;
    for (const auto& item : n) {
      out.push_back(f(item));
      if (!names.insert(out.back().name).second)
        fail(item, "duplicate " + key + " name '" + out.back().name + "'");
    }
    return out;
  }

  RegionSpec region(const YAML::Node& n, const std::string& where) const {
    RegionSpec r;
    if (n.IsScalar()) {
      r.kind = n.as<std::string>();
    } else {
      check_keys(n, {"kind", "radius", "polygon"}, where);
      r.kind = get<std::string>(n, "kind", "", where);
      r.radius = get<double>(n, "radius", r.radius, where);
      r.polygon = get<std::vector<std::vector<double>>>(n, "polygon", {}, where);
    }
    if (r.kind != "all" && r.kind != "path" && r.kind != "polygon" && r.kind != "room")
      fail(n, where + ": kind must be all, path, polygon or room, got '" + r.kind + "'");
    if (r.kind == "path" && !(r.radius > 0)) fail(n, where + ": radius must be > 0 m");
    if (r.kind == "polygon") {
      if (r.polygon.size() < 3) fail(n, where + ": a polygon needs at least 3 [x, y] vertices");
      for (const auto& v : r.polygon)
        if (v.size() != 2) fail(n, where + ": polygon vertices are [x, y]");
    }
    return r;
  }

  // Every override must name a component of the stack (or host / metrics).
  void check_overrides(const ExperimentSpec& s, const YAML::Node& root) const {
    std::set<std::string> comps{"host", "metrics"};
    for (const auto& c : s.stack["components"]) comps.insert(c["name"].as<std::string>(""));
    for (const char* axis : {"worlds", "platforms", "trajectories"})
      for (const auto& item : root[axis])
        if (item.IsMap() && item["overrides"])
          for (const auto& kv : item["overrides"])
            if (!comps.count(kv.first.as<std::string>()))
              fail(kv.first, "override names component '" + kv.first.as<std::string>() +
                                 "', which " + s.stack_file + " does not have (components: " +
                                 join({comps.begin(), comps.end()}) + ")");
  }
};

YAML::Node load_yaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ExperimentError(file + ":" + std::to_string(e.mark.line + 1) +
                          ": YAML syntax error: " + e.msg);
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ExperimentError(path + ": cannot open experiment file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

ExperimentSpec parse_experiment(const std::string& text, const std::string& file) {
  Parser P{file, fs::absolute(fs::path(file)).parent_path()};
  const YAML::Node root = load_yaml(text, file);
  if (!root.IsMap())
    throw ExperimentError(
        file +
        ":1: an experiment file is a map with keys experiment, worlds, platforms, trajectories");
  P.check_keys(root, {"experiment", "worlds", "platforms", "trajectories"}, "the experiment file");
  ExperimentSpec s;
  s.file = fs::absolute(fs::path(file)).lexically_normal().string();

  const YAML::Node e = root["experiment"];
  if (!e.IsDefined()) P.fail(root, "missing 'experiment' section");
  P.check_keys(e,
               {"name", "description", "stack", "duration_s", "timeout_s", "seeds", "reference",
                "metrics", "plots", "energy_baseline", "roi", "roi_sweep", "tradeoff_curve"},
               "experiment");
  s.name = P.get<std::string>(e, "name", fs::path(file).stem().string(), "experiment");
  s.description = P.get<std::string>(e, "description", "", "experiment");
  s.energy_baseline = P.get<std::string>(e, "energy_baseline", "", "experiment");
  if (!e["stack"]) P.fail(e, "missing 'stack' (the host config template, e.g. stack.yaml)");
  s.stack_file = P.path(e["stack"], P.get<std::string>(e, "stack", "", "experiment"), true);
  s.duration_s = P.get<double>(e, "duration_s", s.duration_s, "experiment");
  if (!(s.duration_s > 0))
    P.fail(e["duration_s"], "duration_s must be > 0, got " + std::to_string(s.duration_s));
  s.timeout_s = P.get<double>(e, "timeout_s", 0.0, "experiment");
  if (e["seeds"]) {
    const auto n = e["seeds"];
    if (n.IsScalar())
      s.seeds = {P.get<std::uint64_t>(e, "seeds", 1, "experiment")};
    else
      s.seeds = P.get<std::vector<std::uint64_t>>(e, "seeds", {}, "experiment");
    if (s.seeds.empty()) P.fail(n, "seeds must not be empty");
  }
  if (const YAML::Node r = e["reference"]; r.IsDefined()) {
    if (r.IsScalar()) {
      s.reference.enabled = P.get<bool>(e, "reference", true, "experiment");
    } else {
      P.check_keys(r, {"enabled", "resolution", "extension", "args", "tolerance"},
                   "experiment.reference");
      s.reference.tolerance =
          P.get<double>(r, "tolerance", s.reference.tolerance, "experiment.reference");
      s.reference.enabled = P.get<bool>(r, "enabled", true, "experiment.reference");
      s.reference.resolution =
          P.get<double>(r, "resolution", s.reference.resolution, "experiment.reference");
      s.reference.extension =
          P.get<std::string>(r, "extension", s.reference.extension, "experiment.reference");
      s.reference.args =
          P.get<std::vector<std::string>>(r, "args", s.reference.args, "experiment.reference");
      if (!(s.reference.resolution > 0)) P.fail(r["resolution"], "resolution must be > 0");
    }
  }
  if (const YAML::Node m = e["metrics"]; m.IsDefined()) {
    P.check_keys(
        m, {"detection_radius", "divergence_ate_m", "sample_rate", "ate_align", "require_odometry"},
        "experiment.metrics");
    s.metrics.detection_radius =
        P.get<double>(m, "detection_radius", s.metrics.detection_radius, "experiment.metrics");
    s.metrics.divergence_ate_m =
        P.get<double>(m, "divergence_ate_m", s.metrics.divergence_ate_m, "experiment.metrics");
    s.metrics.sample_rate =
        P.get<double>(m, "sample_rate", s.metrics.sample_rate, "experiment.metrics");
    s.metrics.ate_align =
        P.get<std::string>(m, "ate_align", s.metrics.ate_align, "experiment.metrics");
    s.metrics.require_odometry =
        P.get<bool>(m, "require_odometry", s.metrics.require_odometry, "experiment.metrics");
    if (s.metrics.ate_align != "none" && s.metrics.ate_align != "se3")
      P.fail(m["ate_align"], "ate_align must be none or se3, got '" + s.metrics.ate_align + "'");
  }
  if (e["roi"]) s.roi = P.region(e["roi"], "experiment.roi");
  s.roi_sweep = P.get<std::vector<double>>(e, "roi_sweep", {}, "experiment");
  for (double d : s.roi_sweep)
    if (!(d > 0)) P.fail(e["roi_sweep"], "roi_sweep radii must be > 0 m");
  s.tradeoff_curve = P.get<std::vector<std::string>>(e, "tradeoff_curve", {}, "experiment");
  if (e["plots"]) {
    s.plots = P.get<std::vector<std::string>>(e, "plots", {}, "experiment");
    const std::vector<std::string> known{"trajectory", "tracking_error", "completeness", "pitch",
                                         "map",        "roi_sweep",      "tradeoff"};
    for (const auto& p : s.plots)
      if (std::find(known.begin(), known.end(), p) == known.end())
        P.fail(e["plots"], "unknown plot '" + p + "' (valid: " + Parser::join(known) + ")");
  }

  s.worlds = P.list<WorldSpec>(root, "worlds", [&](const YAML::Node& n) {
    WorldSpec w;
    static_cast<Variant&>(w) =
        P.variant(n, {"file", "target", "targets", "start", "starts", "roi"}, "worlds entry");
    if (!n.IsMap() || !n["file"]) P.fail(n, "world '" + w.name + "' needs 'file' (a world YAML)");
    w.file = P.path(n["file"], P.get<std::string>(n, "file", "", "worlds entry"), true);
    // The start pose: given here, else the world file's own `start: [x, y, yaw_deg]`.
    w.start = P.get<std::vector<double>>(n, "start", {}, "worlds entry");
    // From the world file: its `start` (unless given here) and its floor rectangle.
    try {
      const YAML::Node wf = YAML::LoadFile(w.file);
      if (w.start.empty() && wf.IsMap() && wf["start"])
        w.start = wf["start"].as<std::vector<double>>();
      if (wf.IsMap() && wf["floor"].IsMap() && wf["floor"]["x"] && wf["floor"]["y"]) {
        const auto x = wf["floor"]["x"].as<std::vector<double>>(),
                   y = wf["floor"]["y"].as<std::vector<double>>();
        if (x.size() == 2 && y.size() == 2) w.floor = {x[0], x[1], y[0], y[1]};
      }
    } catch (const YAML::Exception& ex) {
      P.fail(n["file"],
             "cannot read start pose / floor from world file " + w.file + ": " + ex.what());
    }
    if (w.start.empty()) w.start = {0.0, 0.0, 0.0};
    if (w.start.size() != 3) P.fail(n, "start must be [x, y, yaw_deg]");
    if (const YAML::Node st = n["starts"]; st.IsDefined()) {
      if (!st.IsMap()) P.fail(st, "starts must map trajectory names to [x, y, yaw_deg]");
      for (const auto& kv : st) {
        const auto v =
            P.get<std::vector<double>>(st, kv.first.as<std::string>(), {}, "worlds entry starts");
        if (v.size() != 3) P.fail(kv.second, "start must be [x, y, yaw_deg]");
        w.starts[kv.first.as<std::string>()] = v;
      }
    }
    w.target = P.get<std::vector<double>>(n, "target", {}, "worlds entry");
    if (!w.target.empty() && w.target.size() != 2 && w.target.size() != 3)
      P.fail(n["target"], "target must be [x, y] or [x, y, z]");
    if (n.IsMap() && n["targets"]) {  // several true targets: [[x, y, z], ...]
      if (!w.target.empty()) P.fail(n["targets"], "give either target or targets");
      for (const auto& t :
           P.get<std::vector<std::vector<double>>>(n, "targets", {}, "worlds entry")) {
        if (t.size() != 3) P.fail(n["targets"], "targets are [x, y, z] each");
        w.target.insert(w.target.end(), t.begin(), t.end());
      }
    }
    w.roi = s.roi;
    if (n.IsMap() && n["roi"]) w.roi = P.region(n["roi"], "worlds entry roi");
    if (w.roi.kind == "room" && w.floor.empty())
      P.fail(n, "roi kind 'room' needs a floor rectangle in the world file");
    return w;
  });
  s.platforms = P.list<Variant>(
      root, "platforms", [&](const YAML::Node& n) { return P.variant(n, {}, "platforms entry"); });
  s.trajectories = P.list<Variant>(root, "trajectories", [&](const YAML::Node& n) {
    Variant v = P.variant(n, {}, "trajectories entry");
    // Shorthand `- figure8` means planner.shape = figure8.
    if (n.IsScalar()) v.overrides["planner"]["shape"] = v.name;
    return v;
  });

  // The stack template: a host config with a components list.
  const std::string stack_text = read_text(s.stack_file);
  s.stack = load_yaml(stack_text, s.stack_file);
  if (!s.stack.IsMap() || !s.stack["components"].IsSequence())
    throw ExperimentError(s.stack_file +
                          ":1: a stack template is a host config with a 'components' list");
  for (const auto& c : s.stack["components"])
    if (!c.IsMap() || !c["name"] || !c["type"])
      throw ExperimentError(s.stack_file + ":" + std::to_string(c.Mark().line + 1) +
                            ": component needs name and type");
  P.check_overrides(s, root);
  if (!s.energy_baseline.empty() &&
      std::none_of(s.platforms.begin(), s.platforms.end(),
                   [&](const Variant& p) { return p.name == s.energy_baseline; }))
    P.fail(e["energy_baseline"],
           "energy_baseline '" + s.energy_baseline + "' is not one of the platforms");
  for (const auto& name : s.tradeoff_curve)
    if (std::none_of(s.platforms.begin(), s.platforms.end(),
                     [&](const Variant& p) { return p.name == name; }))
      P.fail(e["tradeoff_curve"],
             "tradeoff_curve names '" + name + "', which is not one of the platforms");
  for (const auto& w : s.worlds)
    for (const auto& [traj, v] : w.starts)
      if (std::none_of(s.trajectories.begin(), s.trajectories.end(),
                       [&](const Variant& t) { return t.name == traj; }))
        throw ExperimentError(s.file + ":" + std::to_string(w.line) + ": world '" + w.name +
                              "' has a start for unknown trajectory '" + traj + "'");
  return s;
}

std::string RegionSpec::describe() const {
  char b[96];
  if (kind == "path") {
    std::snprintf(b, sizeof b, "discs of %.2g m around the planned path", radius);
    return b;
  }
  if (kind == "polygon") return "a polygon of " + std::to_string(polygon.size()) + " vertices";
  if (kind == "room") return "the room (the world's floor rectangle)";
  return "the whole reference";
}

ExperimentSpec load_experiment(const std::string& path) {
  return parse_experiment(read_text(path), path);
}

}  // namespace peral::experiment
