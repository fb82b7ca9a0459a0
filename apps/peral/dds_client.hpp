#pragma once
// The host config of a command-line DDS client (topics, echo, record, play, station): system
// clock, default DDS settings (the same discovery as a robot host), domain from --domain, else
// $ROS_DOMAIN_ID, else 0.
#include <cstdlib>
#include <filesystem>
#include <exception>
#include <iomanip>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "peral/host/host.hpp"
#include "peral/host/host_config.hpp"

namespace peral::cli {

inline int default_domain() {
  for (const char* var : {"PERAL_DOMAIN_ID", "ROS_DOMAIN_ID"})
    if (const char* v = std::getenv(var); v && *v) {
      char* end = nullptr;
      long d = std::strtol(v, &end, 10);
      if (end && *end == '\0' && d >= 0 && d <= 232) return static_cast<int>(d);
    }
  return 0;
}

/// `--domain N` over the config's domain (N < 0: not given).
inline void apply_domain(host::HostConfig& cfg, int domain) {
  if (domain < 0) return;
  if (domain > 232)
    throw host::ConfigProblem("--domain " + std::to_string(domain) + ": must be in 0..232");
  cfg.domain_id = domain;
}

/// A client's config is a YAML tree parsed like a host file, so `--set host.KEY=VALUE` (e.g.
/// host.dds.shared_memory=false) gets exactly the file's checks. `components` is its
/// `components:` list; `sets` may also set their params (COMPONENT.PARAM=VALUE).
inline host::HostConfig dds_client_config(
    const std::string& name, int domain, const std::vector<std::string>& sets = {},
    YAML::Node components = YAML::Node(YAML::NodeType::Sequence)) {
  YAML::Node root;
  root["host"]["name"] = name;
  root["host"]["clock"] = "system";
  root["host"]["domain_id"] = default_domain();
  root["components"] = components;
  auto cfg = host::parse_host_config(root, name, std::filesystem::current_path().string(), sets);
  apply_domain(cfg, domain);
  return cfg;
}

inline const char* kSetHelp =
    "Override a setting: host.KEY=VALUE (the host section, e.g. host.dds.shared_memory=false; "
    "same checks as the file) or COMPONENT.PARAM=VALUE (repeatable)";

/// `--secure DIR [--identity NAME]`: DDS Security for this participant with an identity of the
/// keystore DIR (`peral security init`); the identity defaults per command.
struct SecureArgs {
  std::string dir;
  std::string identity;
};
inline void add_secure_options(CLI::App* app, SecureArgs& a, const std::string& default_identity) {
  app->add_option("--secure", a.dir,
                  "DDS Security: keystore of `peral security init` (authenticated, encrypted)");
  app->add_option("--identity", a.identity,
                  "Identity in the --secure keystore (default: " + default_identity + ")");
}
/// Applies --secure/--identity over the config's host.security; --identity alone is an error.
inline void apply_secure(host::HostConfig& cfg, const SecureArgs& a,
                         const std::string& default_identity) {
  if (!a.dir.empty())
    cfg.dds.security = {a.dir, a.identity.empty() ? default_identity : a.identity};
  else if (!a.identity.empty() && cfg.dds.security.enabled())
    cfg.dds.security.identity = a.identity;
  else if (!a.identity.empty())
    throw host::ConfigProblem("--identity " + a.identity +
                              ": needs --secure DIR (or host.security)");
}

/// Exit code of a command body: its own, 2 for a config problem, 1 for any other error.
template <class F>
int guarded(F&& body) {
  try {
    return body();
  } catch (const host::ConfigProblem& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

/// Configure, run for `seconds` (0: until a signal or shutdown), stop; print how it ended and
/// which components failed. 0 when none failed.
inline int run_host(host::Host& h, double seconds, const std::string& who) {
  h.configure();
  auto r = h.run_for(seconds);
  h.stop();
  std::cerr << who << ": stopped (" << r.stop_reason << ") after " << std::fixed
            << std::setprecision(2) << r.sim_seconds << " s "
            << (h.config().sim_clock ? "sim" : "wall") << " time, " << r.wall_seconds
            << " s wall\n";
  for (auto& f : r.failed) std::cerr << who << ": component '" << f << "' failed\n";
  return r.failed.empty() ? 0 : 1;
}

}  // namespace peral::cli
