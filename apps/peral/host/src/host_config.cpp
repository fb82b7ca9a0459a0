#include "peral/host/host_config.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "peral/param_range.hpp"

namespace peral::host {
namespace {

// Where a value came from: the file, or a `--set host.KEY=VALUE` that replaced the file's value
// (or subtree) at that key before parsing.
struct Source {
  std::string file;
  std::vector<std::pair<std::string, std::string>> sets;  ///< key path ("host.dds.udp") -> --set

  // The --set that gave `key` (the key itself or a subtree of a set path), or null.
  const std::string* set_of(const std::string& key) const {
    for (auto it = sets.rbegin(); it != sets.rend(); ++it)  // the last one given wins
      if (key == it->first || key.rfind(it->first + ".", 0) == 0) return &it->second;
    return nullptr;
  }
  // "--set ..." when a set gave `key`; else FILE:LINE, naming the sets below `key` that took part
  // (e.g. "udp and shared_memory cannot both be false" after --set host.dds.udp=false).
  std::string where(const YAML::Node& n, const std::string& key) const {
    if (const auto* s = set_of(key)) return "--set " + *s;
    std::string below;
    for (const auto& [path, text] : sets)
      if (path.rfind(key + ".", 0) == 0) below += (below.empty() ? "--set " : ", --set ") + text;
    if (n.Mark().is_null()) return below.empty() ? file : below;
    const std::string at = file + ":" + std::to_string(n.Mark().line + 1);
    return below.empty() ? at : at + " (with " + below + ")";
  }
  // Relative paths of the file are relative to it; those of a --set to the current directory.
  std::filesystem::path resolve(const std::string& key, const std::filesystem::path& p,
                                const std::string& base_dir) const {
    if (p.is_absolute()) return p;
    return set_of(key) ? std::filesystem::absolute(p) : std::filesystem::path(base_dir) / p;
  }
};

[[noreturn]] void problem(const Source& src, const YAML::Node& n, const std::string& key,
                          const std::string& msg) {
  throw ConfigProblem(src.where(n, key) + ": " + key + ": " + msg);
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// Reject keys of `map` that are not in `allowed`, suggesting the closest.
void check_keys(const Source& src, const YAML::Node& map, const std::string& ctx,
                const std::vector<std::string>& allowed) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    const auto key = it->first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string hint = did_you_mean(key, allowed);
    problem(src, it->first, ctx + key,
            "unknown key" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                "; valid: " + join(allowed));
  }
}

template <class T>
T get(const Source& src, const YAML::Node& n, const std::string& key, const char* type) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    problem(src, n, key, std::string("expected ") + type + ", got '" + YAML::Dump(n) + "'");
  }
}

// A number of the host section within `range` (NaN never is).
double number(const Source& src, const YAML::Node& n, const std::string& key, const Range& range,
              const std::string& unit) {
  const double v = get<double>(src, n, key, "double");
  if (std::isnan(v)) problem(src, n, key, "NaN is not a valid value");
  if (!range.contains(v)) problem(src, n, key, range.violation(v, unit));
  return v;
}

// yaml-cpp keeps both entries of a repeated key and answers lookups with the first, so a
// repeated key would silently lose one of the two values: refuse it, anywhere in the file. Keys
// are plain scalars: a `? [1, 2]` key made every key lookup after it throw yaml-cpp's "bad
// conversion" without file or key (found by fuzz_yaml).
// The walk also bounds the tree: aliases share nodes, so a 433-byte file of ten lists of ten
// aliases each expands to 10^9 nodes and hung `peral check` (and every later walk of the tree).
constexpr std::size_t kMaxConfigNodes = 100000;  // the largest config in config/ has ~420
// Nesting bound: yaml-cpp accepts an anchor used inside itself (`&l [*l]`), a cycle this walk
// would follow until the stack overflowed (fuzz_yaml, CI 03:15); configs nest < 10 levels.
constexpr std::size_t kMaxConfigDepth = 64;

void reject_duplicate_keys(const Source& src, const YAML::Node& n, const std::string& path,
                           std::size_t& nodes, std::size_t depth = 0) {
  if (++nodes > kMaxConfigNodes)
    problem(src, n, path.empty() ? "(root)" : path,
            "more than " + std::to_string(kMaxConfigNodes) +
                " YAML nodes with aliases expanded: refused");
  if (depth > kMaxConfigDepth)
    problem(src, n, path.empty() ? "(root)" : path.substr(0, 200),
            "nested deeper than " + std::to_string(kMaxConfigDepth) +
                " levels (or an alias used inside its own anchor): refused");
  if (n.IsMap()) {
    std::map<std::string, int> first_line;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar())
        problem(src, it->first, path.empty() ? "(key)" : path + ".(key)",
                "a key must be a plain name, not a list, a map or empty");
      const std::string key = it->first.Scalar();
      const std::string at = path.empty() ? key : path + "." + key;
      const auto [pos, fresh] = first_line.emplace(key, it->first.Mark().line + 1);
      if (!fresh)
        problem(src, it->first, at,
                "duplicate key (first given at line " + std::to_string(pos->second) + ")");
      reject_duplicate_keys(src, it->second, at, nodes, depth + 1);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      reject_duplicate_keys(src, n[i], path + "[" + std::to_string(i) + "]", nodes, depth + 1);
  }
}

std::vector<std::string> string_list(const Source& src, const YAML::Node& n,
                                     const std::string& key) {
  if (n.IsScalar()) return {n.as<std::string>()};
  return get<std::vector<std::string>>(src, n, key, "a string or a list of strings");
}

void parse_dds(HostConfig& cfg, const Source& src, const YAML::Node& n) {
  if (n.IsScalar()) {
    cfg.dds.enabled = get<bool>(src, n, "host.dds", "bool or map");
    return;
  }
  if (!n.IsMap()) problem(src, n, "host.dds", "expected bool or map");
  check_keys(src, n, "host.dds.",
             {"enabled", "peers", "interfaces", "localhost_only", "shared_memory", "udp", "profile",
              "participant_profile"});
  if (n["enabled"]) cfg.dds.enabled = get<bool>(src, n["enabled"], "host.dds.enabled", "bool");
  if (n["peers"]) cfg.dds.peers = string_list(src, n["peers"], "host.dds.peers");
  if (n["interfaces"])
    cfg.dds.interfaces = string_list(src, n["interfaces"], "host.dds.interfaces");
  if (n["localhost_only"])
    cfg.dds.localhost_only = get<bool>(src, n["localhost_only"], "host.dds.localhost_only", "bool");
  if (n["shared_memory"])
    cfg.dds.shared_memory = get<bool>(src, n["shared_memory"], "host.dds.shared_memory", "bool");
  if (n["udp"]) cfg.dds.udp = get<bool>(src, n["udp"], "host.dds.udp", "bool");
  if (!cfg.dds.udp && !cfg.dds.shared_memory)
    problem(src, n, "host.dds", "udp and shared_memory cannot both be false");
  if (n["profile"]) {
    const auto p = src.resolve("host.dds.profile",
                               get<std::string>(src, n["profile"], "host.dds.profile", "string"),
                               cfg.base_dir);
    if (!std::filesystem::exists(p))
      problem(src, n["profile"], "host.dds.profile", "file not found: " + p.string());
    cfg.dds.profile = p.string();
  }
  if (n["participant_profile"])
    cfg.dds.participant_profile =
        get<std::string>(src, n["participant_profile"], "host.dds.participant_profile", "string");
}

// host.security: DIR (identity "robot") or {dir: DIR, identity: NAME}; DIR relative to the file.
void parse_security(HostConfig& cfg, const Source& src, const YAML::Node& n) {
  std::string dir, identity = "robot", dir_key = "host.security";
  if (n.IsScalar()) {
    dir = get<std::string>(src, n, "host.security", "keystore directory or {dir, identity}");
  } else if (n.IsMap()) {
    check_keys(src, n, "host.security.", {"dir", "identity"});
    if (!n["dir"])
      problem(src, n, "host.security.dir",
              "missing required value (the keystore of peral security init)");
    dir = get<std::string>(src, n["dir"], "host.security.dir", "string");
    dir_key = "host.security.dir";
    if (n["identity"])
      identity = get<std::string>(src, n["identity"], "host.security.identity", "string");
  } else {
    problem(src, n, "host.security", "expected a keystore directory or {dir, identity}");
  }
  if (dir.empty()) problem(src, n, "host.security", "empty keystore directory");
  cfg.dds.security = {src.resolve(dir_key, dir, cfg.base_dir).string(), identity};
}

void parse_host(HostConfig& cfg, const Source& src, const YAML::Node& h) {
  if (!h.IsMap()) problem(src, h, "host", "expected a map");
  check_keys(src, h, "host.",
             {"name", "domain_id", "clock", "pace", "clock_period", "seed", "plugin_path",
              "on_failure", "dds", "profile", "security"});
  if (h["name"]) cfg.name = get<std::string>(src, h["name"], "host.name", "string");
  if (h["domain_id"]) {
    cfg.domain_id = get<int>(src, h["domain_id"], "host.domain_id", "int");
    if (cfg.domain_id < 0 || cfg.domain_id > 232)
      problem(src, h["domain_id"], "host.domain_id",
              "must be in 0..232, got " + std::to_string(cfg.domain_id));
  }
  if (h["clock"]) {
    auto c = get<std::string>(src, h["clock"], "host.clock", "string");
    if (c != "sim" && c != "system")
      problem(src, h["clock"], "host.clock", "'" + c + "' is not valid; valid: system, sim");
    cfg.sim_clock = c == "sim";
  }
  // pace: 0 = as fast as possible, else a multiple of real time; clock_period within the
  // host's timer bounds (10 us .. 1 h is all a Clock topic needs).
  if (h["pace"])
    cfg.pace = number(src, h["pace"], "host.pace", Range::closed(0.0, 1e4), "x real time");
  if (h["clock_period"])
    cfg.clock_period =
        number(src, h["clock_period"], "host.clock_period", Range::closed(1e-5, 3600.0), "s");
  if (h["seed"]) cfg.seed = get<std::uint64_t>(src, h["seed"], "host.seed", "unsigned int");
  if (h["plugin_path"]) {
    cfg.plugin_path.clear();
    for (auto p : string_list(src, h["plugin_path"], "host.plugin_path")) {
      cfg.plugin_path.push_back(src.resolve("host.plugin_path", p, cfg.base_dir).string());
    }
  }
  if (h["on_failure"]) {
    cfg.on_failure = get<std::string>(src, h["on_failure"], "host.on_failure", "string");
    if (cfg.on_failure != "continue" && cfg.on_failure != "stop")
      problem(src, h["on_failure"], "host.on_failure",
              "'" + cfg.on_failure + "' is not valid; valid: continue, stop");
  }
  if (h["dds"]) parse_dds(cfg, src, h["dds"]);
  if (h["security"]) parse_security(cfg, src, h["security"]);
  if (h["profile"]) {
    // A path (relative to the config file) or true (table only) / false.
    const YAML::Node p = h["profile"];
    bool on = false;
    if (YAML::convert<bool>::decode(p, on)) {
      cfg.profile = {on, ""};
    } else {
      std::filesystem::path fp = get<std::string>(src, p, "host.profile", "a file path or a bool");
      if (fp.empty()) problem(src, p, "host.profile", "expected a file path or a bool");
      cfg.profile = {true, src.resolve("host.profile", fp, cfg.base_dir).string()};
    }
  }
}

void parse_components(HostConfig& cfg, const Source& src, const YAML::Node& list) {
  if (!list.IsSequence())
    problem(src, list, "components", "expected a list of {name, type, params, remaps}");
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node c = list[i];
    const std::string ctx = "components[" + std::to_string(i) + "]";
    if (!c.IsMap()) problem(src, c, ctx, "expected a map with name and type");
    check_keys(src, c, ctx + ".", {"name", "type", "params", "remaps", "enabled"});
    if (c["enabled"] && !get<bool>(src, c["enabled"], ctx + ".enabled", "bool")) continue;
    ComponentConfig cc;
    cc.line = c.Mark().line + 1;
    if (!c["type"]) problem(src, c, ctx + ".type", "missing required value");
    cc.type = get<std::string>(src, c["type"], ctx + ".type", "string");
    cc.name = c["name"] ? get<std::string>(src, c["name"], ctx + ".name", "string") : cc.type;
    if (cc.name.empty() || cc.name.find_first_of(" ./") != std::string::npos)
      problem(src, c["name"] ? c["name"] : c, ctx + ".name",
              "'" + cc.name + "' must be non-empty without spaces, '.' or '/'");
    if (!names.insert(cc.name).second)
      problem(src, c["name"] ? c["name"] : c, ctx + ".name",
              "duplicate component name '" + cc.name + "'");
    cc.params = c["params"] ? c["params"]
                            : YAML::Node(YAML::NodeType::Map);  // not cloned: keeps line marks
    if (cc.params.IsNull()) cc.params = YAML::Node(YAML::NodeType::Map);
    if (!cc.params.IsMap())
      problem(src, c["params"], ctx + ".params", "expected a map of param: value");
    if (c["remaps"]) {
      if (!c["remaps"].IsMap())
        problem(src, c["remaps"], ctx + ".remaps", "expected a map of from: to topic names");
      for (auto it = c["remaps"].begin(); it != c["remaps"].end(); ++it)
        cc.remaps[it->first.as<std::string>()] =
            get<std::string>(src, it->second, ctx + ".remaps", "string");
    }
    cfg.components.push_back(std::move(cc));
  }
}

bool is_host_set(const std::string& assignment) {
  return assignment.rfind("host.", 0) == 0;
}

// `--set host.A.B=VALUE`: VALUE (YAML) replaces host.A.B of the tree, maps made on the way, so the
// host section is then parsed (and checked) as if the file said it.
void apply_host_set(YAML::Node root, const std::string& text, Source& src) {
  const auto eq = text.find('=');
  std::vector<std::string> parts;
  if (eq != std::string::npos) {
    std::stringstream ss(text.substr(0, eq));
    for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  }
  if (parts.size() < 2 || std::find(parts.begin(), parts.end(), "") != parts.end() ||
      text.substr(0, eq).back() == '.')
    throw ConfigProblem("--set " + text + ": expected host.KEY=VALUE (e.g. host.pace=1)");
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigProblem("--set " + text + ": value is not valid YAML: " + e.msg);
  }
  YAML::Node node = root;
  std::string at;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    at += (at.empty() ? "" : ".") + parts[i];
    YAML::Node next = node[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(node[parts[i]]);
    } else if (!next.IsMap()) {
      throw ConfigProblem("--set " + text + ": " + at + " is '" + YAML::Dump(next) + "' in " +
                          src.where(next, at) + ", not a map");
    }
    node.reset(next);  // rebind (operator= would overwrite the node's content)
  }
  node[parts.back()] = value;
  src.sets.emplace_back(text.substr(0, eq), text);
  std::size_t nodes = 0;
  reject_duplicate_keys(src, value, text.substr(0, eq), nodes);
}

}  // namespace

HostConfig parse_host_config(const YAML::Node& root, const std::string& source,
                             const std::string& base_dir, const std::vector<std::string>& sets) {
  HostConfig cfg;
  cfg.source = source;
  cfg.base_dir = base_dir;
  cfg.plugin_path = default_plugin_path();
  Source src{source, {}};
  if (!root.IsMap())
    throw ConfigProblem(source + ":1: expected a map with 'host' and 'components'");
  std::size_t nodes = 0;
  reject_duplicate_keys(src, root, "", nodes);
  for (const auto& s : sets)
    if (is_host_set(s)) apply_host_set(root, s, src);
  check_keys(src, root, "", {"host", "components"});
  if (root["host"]) parse_host(cfg, src, root["host"]);
  if (!root["components"]) throw ConfigProblem(source + ":1: components: missing required list");
  parse_components(cfg, src, root["components"]);
  for (const auto& s : sets)
    if (!is_host_set(s)) apply_override(cfg, s);
  return cfg;
}

HostConfig load_host_config(const std::string& file, const std::vector<std::string>& sets) {
  if (!std::filesystem::exists(file)) throw ConfigProblem(file + ": file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw ConfigProblem(file + ":" + std::to_string(e.mark.line + 1) +
                        ": YAML syntax error: " + e.msg);
  }
  auto dir = std::filesystem::absolute(file).parent_path().string();
  return parse_host_config(root, file, dir, sets);
}

void apply_override(HostConfig& cfg, const std::string& a) {
  auto eq = a.find('=');
  auto dot = a.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw ConfigProblem("--set " + a + ": expected COMPONENT.PARAM=VALUE or host.KEY=VALUE");
  if (is_host_set(a))  // a caller bug, not the user's: host.* must go through the parser
    throw ConfigProblem("--set " + a + ": host.* is applied while the config is parsed");
  std::string comp = a.substr(0, dot), key = a.substr(dot + 1, eq - dot - 1),
              value = a.substr(eq + 1);
  std::vector<std::string> names;
  for (auto& c : cfg.components) {
    names.push_back(c.name);
    if (c.name != comp) continue;
    try {
      c.params[key] = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw ConfigProblem("--set " + a + ": value is not valid YAML: " + e.msg);
    }
    return;
  }
  std::string hint = did_you_mean(comp, names);
  throw ConfigProblem("--set " + a + ": no component named '" + comp + "'" +
                      (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                      "; components: " + join(names));
}

std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates) {
  auto dist = [](const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] =
            std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
    return prev[b.size()];
  };
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const auto& c : candidates) {
    auto d = dist(key, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

std::vector<std::string> default_plugin_path() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("PERAL_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) out.push_back(item);
  }
  char buf[4096];
  auto n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) {
    buf[n] = 0;
    out.push_back(
        (std::filesystem::path(buf).parent_path().parent_path() / "lib" / "peral").string());
  }
  return out;
}

}  // namespace peral::host
