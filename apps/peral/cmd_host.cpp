// run / check / components: the runtime host from the command line.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "dds_client.hpp"
#include "peral/host/host.hpp"

namespace peral::cli {
namespace {

struct RunArgs {
  std::string file;
  double seconds{0};
  std::vector<std::string> sets;
  std::string dump_topics;
  int domain{-1};            ///< --domain (-1: the config's)
  bool profile{false};       ///< --profile given
  std::string profile_file;  ///< its optional FILE
  bool fast_exit{false};     ///< --fast-exit: no teardown after a clean stop
  SecureArgs secure;  ///< --secure DIR [--identity NAME] (DDS Security; default identity robot)
};

host::HostConfig load(const RunArgs& a) {
  auto cfg = host::load_host_config(a.file, a.sets);
  apply_domain(cfg, a.domain);
  apply_secure(cfg, a.secure, "robot");
  if (a.profile) {
    cfg.profile.enabled = true;
    if (!a.profile_file.empty()) cfg.profile.path = a.profile_file;
  }
  return cfg;
}

int run(const RunArgs& a) {
  try {
    auto cfg = load(a);
    host::Host::install_signal_handlers();
    host::Host h(cfg);
    h.configure();
    h.start();
    // Readiness line: every component has started; tests and scripts wait for it.
    std::cerr << "peral: running " << a.file << " (" << cfg.components.size() << " components)"
              << std::endl;
    auto r = h.run_for(a.seconds);
    h.stop();
    std::cerr << "peral run: stopped (" << r.stop_reason << ") after " << std::fixed
              << std::setprecision(2) << r.sim_seconds << " s " << (cfg.sim_clock ? "sim" : "wall")
              << " time, " << r.wall_seconds << " s wall";
    if (cfg.sim_clock && r.wall_seconds > 0)
      std::cerr << " (" << r.sim_seconds / r.wall_seconds << "x real time)";
    std::cerr << "\n";
    for (auto& f : r.failed) std::cerr << "peral run: component '" << f << "' failed\n";
    if (cfg.profile.enabled) {
      std::cout << "\n";
      host::print_profile(std::cout, h.profile());
      if (!cfg.profile.path.empty())
        std::cout << "\nprofile written to " << cfg.profile.path << "\n";
    }
    const int code = r.failed.empty() || cfg.on_failure == "continue" ? 0 : 1;
    if (a.fast_exit) {
      // Everything is written (stop() saved maps and metrics atomically, logs go to stderr);
      // destroying the components only frees memory the OS frees anyway: an octree of ~10^6
      // nodes, node by node, is a few percent of a 60 s lockstep run's CPU.
      std::cout.flush();
      std::cerr.flush();
      std::fflush(nullptr);
      std::_Exit(code);
    }
    return code;
  } catch (const host::ConfigProblem& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

void print_topics(host::Host& h) {
  std::cout << std::left << std::setw(24) << "topic" << std::setw(34) << "type" << std::setw(9)
            << "qos"
            << "publishers -> subscribers\n";
  for (auto& t : h.topics()) {
    std::string pubs, subs;
    for (auto& p : t.publishers) pubs += (pubs.empty() ? "" : ",") + p;
    for (auto& s : t.subscribers) subs += (subs.empty() ? "" : ",") + s;
    std::cout << std::setw(24) << t.name << std::setw(34) << t.type << std::setw(9) << t.qos
              << (pubs.empty() ? "-" : pubs) << " -> " << (subs.empty() ? "-" : subs) << "\n";
  }
}

int check(const RunArgs& a) {
  try {
    auto cfg = load(a);
    host::Host h(cfg);
    h.configure(/*dry_run=*/true);
    std::cout << a.file << ": OK (" << cfg.components.size() << " components, clock "
              << (cfg.sim_clock ? "sim" : "system") << ", domain " << cfg.domain_id << ")\n";
    for (auto& s : h.status()) std::cout << "  " << s.name << " (" << s.type << ")\n";
    print_topics(h);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}

int components(const std::string& describe) {
  host::HostConfig cfg;
  cfg.plugin_path = host::default_plugin_path();
  cfg.dds.enabled = false;
  host::Host h(cfg);
  if (describe.empty()) {
    const auto types = h.plugins().available();
    std::size_t w = 0;
    for (const auto& type : types) w = std::max(w, type.size());
    for (const auto& type : types) {
      std::cout << std::left << std::setw(int(w + 2)) << type;
      try {
        std::cout << h.plugins().load(type).summary << "\n";
      } catch (const std::exception& e) {
        std::cout << "(broken: " << e.what() << ")\n";
      }
    }
    return 0;
  }
  try {
    host::ComponentConfig c;
    c.name = describe;
    c.type = describe;
    c.params = YAML::Node(YAML::NodeType::Map);
    h.configure(/*dry_run=*/true, /*partial=*/true);
    h.add_component(c);
    auto& info = h.plugins().load(describe);
    std::cout << describe << ": " << info.summary << "\n\nparams:\n";
    for (auto& p : h.params_of(describe)) {
      std::cout << "  " << p.key << " (" << p.type << (p.unit.empty() ? "" : ", " + p.unit) << ")"
                << (p.range ? " in " + p.range->text() : "") << (p.required ? " REQUIRED" : "")
                << "\n      " << p.doc << "\n      default: " << p.default_value;
      if (!p.choices.empty()) {
        std::cout << "; choices:";
        for (auto& ch : p.choices) std::cout << " " << ch;
      }
      std::cout << "\n";
    }
    std::cout << "\ntopics:\n";
    print_topics(h);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}

void add_host_commands(CLI::App& app, Exit& exit) {
  static RunArgs ra, ca;
  auto* run_cmd = app.add_subcommand("run", "Run a host config (components from YAML)");
  run_cmd->add_option("file", ra.file, "Host YAML")->required();
  run_cmd->add_option("--for", ra.seconds,
                      "Run for SECONDS (sim or wall time); default: until Ctrl-C");
  run_cmd->add_option("--set", ra.sets, kSetHelp);
  run_cmd->add_option("--domain", ra.domain, "DDS domain id (0..232), overrides host.domain_id");
  add_secure_options(run_cmd, ra.secure, "robot, or host.security.identity");
  auto* prof =
      run_cmd
          ->add_option(
              "--profile", ra.profile_file,
              "Print CPU time and latency per component and callback, messages per topic; "
              "also write them to FILE (JSON for *.json, else CSV). Put it after the config file")
          ->expected(0, 1);
  run_cmd->add_flag("--fast-exit", ra.fast_exit,
                    "After a clean stop, exit without destroying the components (the experiment "
                    "runner's children: everything is written by then)");
  run_cmd->callback([&exit, prof] {
    ra.profile = prof->count() > 0;
    exit.code = run(ra);
  });

  auto* check_cmd = app.add_subcommand("check", "Validate a host config without running it");
  check_cmd->add_option("file", ca.file, "Host YAML")->required();
  check_cmd->add_option("--set", ca.sets, kSetHelp);
  check_cmd->add_option("--domain", ca.domain, "DDS domain id (0..232), overrides host.domain_id");
  add_secure_options(check_cmd, ca.secure, "robot, or host.security.identity");
  check_cmd->callback([&exit] { exit.code = check(ca); });

  static std::string describe_name;
  auto* comp = app.add_subcommand("components", "List component types, or describe one");
  auto* desc = comp->add_subcommand(
      "describe", "Print a component's params (type, unit, default, doc) and topics");
  desc->add_option("name", describe_name, "Component type")->required();
  desc->callback([&exit] { exit.code = components(describe_name); });
  comp->callback([&exit, desc] {
    if (!desc->parsed()) exit.code = components("");
  });
}

}  // namespace
PERAL_CLI_COMMAND(add_host_commands)
}  // namespace peral::cli
