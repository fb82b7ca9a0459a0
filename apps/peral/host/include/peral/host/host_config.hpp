#pragma once
// The host YAML: `host:` settings and the `components:` list. Parsing checks structure and
// types; param keys are checked later against what each component declares.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace peral::host {

/// A config problem, already formatted as "FILE:LINE: key: message".
class ConfigProblem : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `host.security` / `--secure DIR`: DDS Security for this participant (apps/peral/security).
struct SecurityConfig {
  std::string dir;       ///< keystore made by `peral security init`; empty = security off
  std::string identity;  ///< identity in it (DIR/identities/NAME)
  bool enabled() const { return !dir.empty(); }
};

struct DdsConfig {
  bool enabled{true};
  std::vector<std::string>
      peers;  ///< unicast discovery peers, besides multicast discovery (ROS 2's default)
  std::vector<std::string> interfaces;  ///< UDP interface whitelist (empty: all)
  bool localhost_only{false};  ///< this machine only (127.0.0.1); also $PERAL_LOCALHOST_ONLY=1 /
                               ///< $ROS_LOCALHOST_ONLY=1
  bool shared_memory{true};    ///< SHM transport between processes on one host
  bool udp{true};  ///< UDP transport; false = shared memory only (one host, no 64 kB fragmentation)
  std::string profile;              ///< Fast DDS XML profile file (overrides the above)
  std::string participant_profile;  ///< profile name inside `profile`
  SecurityConfig security;          ///< from host.security (not host.dds)
};

/// `--profile` / `host.profile`: per-callback CPU and latency, per-topic counts.
struct ProfileConfig {
  bool enabled{false};
  std::string path;  ///< written at stop: JSON for *.json, else CSV; "" = table only
};

struct ComponentConfig {
  std::string name;
  std::string type;
  YAML::Node params;                          ///< map (may be empty)
  std::map<std::string, std::string> remaps;  ///< topic from -> to
  int line{0};                                ///< 1-based line of the entry
};

struct HostConfig {
  std::string source{"<config>"};  ///< file name for messages
  std::string base_dir{"."};       ///< directory of the config file (relative paths in params)
  std::string name{"peral"};
  int domain_id{0};
  bool sim_clock{false};
  double pace{0.0};  ///< sim clock only: 0 = as fast as possible, 1 = real time, 2 = twice...
  double clock_period{0.1};  ///< [s] sim time between Clock samples
  std::uint64_t seed{1};
  std::vector<std::string> plugin_path;
  std::string on_failure{"continue"};  ///< continue | stop
  DdsConfig dds;
  ProfileConfig profile;
  std::vector<ComponentConfig> components;
};

/// Load and parse FILE with `--set` assignments (see parse_host_config).
HostConfig load_host_config(const std::string& file, const std::vector<std::string>& sets = {});
/// Parse a host YAML tree. `sets` are `--set` assignments, VALUE parsed as YAML:
/// `host.KEY[.SUB...]=VALUE` replaces that value of the tree's host section (maps made on the way)
/// before it is parsed, so it gets the file's checks; errors name the --set, and relative paths it
/// gives are relative to the current directory. The tree is edited in place.
/// `COMPONENT.PARAM=VALUE` is then applied to the parsed component (apply_override).
HostConfig parse_host_config(const YAML::Node& root, const std::string& source,
                             const std::string& base_dir = ".",
                             const std::vector<std::string>& sets = {});
/// Apply `--set COMPONENT.PARAM=VALUE` (VALUE parsed as YAML) to a parsed config. Throws
/// ConfigProblem; host.* is refused here (it must be given to load/parse_host_config).
void apply_override(HostConfig& cfg, const std::string& assignment);
/// Closest candidate by edit distance, or "" when nothing is close.
std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates);
/// Default plugin directory: $PERAL_PLUGIN_PATH, else <dir of executable>/../lib/peral.
std::vector<std::string> default_plugin_path();

}  // namespace peral::host
