// topics / echo: look at a live system over Fast DDS (e.g. from the ground station).
#include <chrono>
#include <iomanip>
#include <iostream>
#include <map>
#include <thread>

#include "commands.hpp"
#include "dds_client.hpp"
#include "message_registry.hpp"
#include "peral/host/dds_bridge.hpp"
#include "peral/host/host.hpp"

namespace peral::cli {
namespace {

constexpr double kDiscovery = 5.0;  ///< [s] echo without --timeout: how long to find a publisher

struct DdsArgs {
  int domain{-1};
  double wait{2.0};
  std::vector<std::string> peers;
  bool localhost{false};
  std::string topic;
  int count{0};
  bool latched{false};
  double timeout{0};
  std::vector<std::string> sets;  ///< --set host.KEY=VALUE
  SecureArgs secure;
};

host::HostConfig station_config(const DdsArgs& a) {
  auto cfg = dds_client_config("peral_cli", a.domain, a.sets);
  if (!a.peers.empty()) cfg.dds.peers = a.peers;
  if (a.localhost) cfg.dds.localhost_only = true;
  apply_secure(cfg, a.secure, "station");
  return cfg;
}

int topics(const DdsArgs& a) {
  return guarded([&] {
    host::Host::install_signal_handlers();
    host::Host h(station_config(a));
    h.configure();
    h.start();
    std::this_thread::sleep_for(std::chrono::duration<double>(a.wait));
    auto found = h.dds()->discovered();
    std::map<std::string, std::shared_ptr<std::atomic<int>>> counts;
    for (auto& t : found) {
      if (t.writers <= 0 || t.name == "diagnostics") continue;
      auto* mt = find_message_type(t.dds_type);
      if (!mt) continue;
      auto c = std::make_shared<std::atomic<int>>(0);
      counts[t.name] = c;
      h.subscribe_external(t.name, *mt->ops, Qos::sensor(),
                           [c](const std::shared_ptr<const void>&) { ++*c; });
    }
    h.run_for(a.wait);
    std::cout << std::left << std::setw(24) << "topic" << std::setw(42) << "type" << std::setw(9)
              << "writers" << std::setw(9) << "readers"
              << "rate [Hz]\n";
    for (auto& t : found) {
      std::cout << std::setw(24) << t.name << std::setw(42) << t.dds_type << std::setw(9)
                << t.writers << std::setw(9) << t.readers;
      auto it = counts.find(t.name);
      if (it != counts.end())
        std::cout << std::fixed << std::setprecision(1) << *it->second / a.wait;
      else
        std::cout << "-";
      std::cout << "\n";
    }
    if (found.empty())
      std::cout << "(no topics seen on domain " << h.config().domain_id << " within " << a.wait
                << " s)\n";
    return 0;
  });  // a DDS Security file that cannot be used is a config problem too
}

int echo(const DdsArgs& a) {
  return guarded([&] {
    host::Host::install_signal_handlers();
    host::Host h(station_config(a));
    h.configure();
    h.start();
    // --timeout is one deadline for discovery and samples (it used to cover the samples only,
    // after a fixed 5 s of discovery); without it, discovery gives up after kDiscovery.
    const auto t0 = std::chrono::steady_clock::now();
    const double discover_for = a.timeout > 0 ? a.timeout : kDiscovery;
    const auto since_start = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    std::cerr << "peral echo: waiting for a publisher of '" << a.topic << "' on domain "
              << h.config().domain_id << " (up to " << discover_for << " s)" << std::endl;
    const MessageType* mt = nullptr;
    while (!mt && !host::Host::signal_received() && since_start() < discover_for) {
      for (auto& t : h.dds()->discovered())
        if (t.name == a.topic && t.writers > 0) mt = find_message_type(t.dds_type);
      if (!mt) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!mt) {
      std::cerr << "error: no publisher of topic '" << a.topic << "' with a known type on domain "
                << h.config().domain_id << " within " << discover_for << " s\n";
      return 1;
    }
    std::atomic<int> n{0};
    // Best effort + volatile matches every writer (sensor, state, latched); --latched asks for
    // the writer's stored sample as a late joiner (reliable writers only).
    h.subscribe_external(a.topic, *mt->ops, a.latched ? Qos::latched() : Qos::sensor(10),
                         [&](const std::shared_ptr<const void>& m) {
                           if (a.count > 0 && n >= a.count) return;
                           std::cout << mt->print(m.get()) << "---" << std::endl;
                           ++n;
                         });
    while (!host::Host::signal_received() && (a.count <= 0 || n < a.count)) {
      if (a.timeout > 0 && since_start() > a.timeout) {
        std::cerr << "error: timeout after " << a.timeout << " s with " << n << " samples\n";
        return 1;
      }
      h.run_for(0.1);
    }
    return 0;
  });  // a DDS Security file that cannot be used is a config problem too
}

void add_dds_commands(CLI::App& app, Exit& exit) {
  static DdsArgs ta, ea;
  auto* t = app.add_subcommand("topics", "List live DDS topics of a domain with type and rate");
  t->add_option("--domain", ta.domain, "DDS domain id (default: $ROS_DOMAIN_ID, else 0)");
  t->add_option("--wait", ta.wait, "Seconds to discover, then seconds to measure rates");
  t->add_option("--peer", ta.peers,
                "Unicast discovery peer besides multicast, e.g. the robot's address (repeatable)");
  t->add_flag("--localhost", ta.localhost,
              "This machine only (127.0.0.1), like ROS_LOCALHOST_ONLY=1");
  t->add_option("--set", ta.sets,
                "Override a host setting: host.KEY=VALUE, e.g. host.dds.shared_memory=false "
                "(repeatable)");
  add_secure_options(t, ta.secure, "station");
  t->callback([&exit] { exit.code = topics(ta); });
  auto* e = app.add_subcommand("echo", "Print samples of a topic received over DDS");
  e->add_option("topic", ea.topic, "Topic name, e.g. map/stats")->required();
  e->add_option("--domain", ea.domain, "DDS domain id (default: $ROS_DOMAIN_ID, else 0)");
  e->add_option("--count", ea.count, "Exit after N samples (0: until Ctrl-C)");
  e->add_flag("--latched", ea.latched,
              "Subscribe as a late joiner of a latched topic (gets the stored sample)");
  e->add_option("--timeout", ea.timeout,
                "Give up after SECONDS (discovery included) without enough samples (exit 1); "
                "default: 5 s to find a publisher, then until Ctrl-C or --count");
  e->add_option("--peer", ea.peers,
                "Unicast discovery peer besides multicast, e.g. the robot's address (repeatable)");
  e->add_flag("--localhost", ea.localhost,
              "This machine only (127.0.0.1), like ROS_LOCALHOST_ONLY=1");
  e->add_option("--set", ea.sets,
                "Override a host setting: host.KEY=VALUE, e.g. host.dds.shared_memory=false "
                "(repeatable)");
  add_secure_options(e, ea.secure, "station");
  e->callback([&exit] { exit.code = echo(ea); });
}

}  // namespace
PERAL_CLI_COMMAND(add_dds_commands)
}  // namespace peral::cli
