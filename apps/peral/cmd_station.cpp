// station: the operator's ground station — joins a DDS domain (before or after the robot, and
// across robot restarts) and serves the browser view on localhost.
#include <filesystem>
#include <iostream>
#include <random>

#include "commands.hpp"
#include "dds_client.hpp"
#include "peral/host/host.hpp"

namespace peral::cli {
namespace {

struct StationArgs {
  int domain{-1};
  int port{8080};
  std::string bind{"127.0.0.1"};
  bool teleop{false};
  std::string map_out{"station_map.bt"};
  double seconds{0};
  std::vector<std::string> sets;
  SecureArgs secure;
};

// The page's credential when DDS Security is on: 128 random bits, hex.
std::string random_token() {
  std::random_device rd;  // /dev/urandom on Linux
  std::string t;
  const char* hex = "0123456789abcdef";
  for (int i = 0; i < 8; ++i) {
    const unsigned v = rd();
    for (int k = 0; k < 4; ++k) t += hex[(v >> (4 * k)) & 0xf];
  }
  return t;
}

int station(const StationArgs& a) {
  return guarded([&] {
    host::Host::install_signal_handlers();
    YAML::Node c;
    c["name"] = "station";
    c["type"] = "station";
    c["params"]["http_port"] = a.port;
    c["params"]["http_bind"] = a.bind;
    c["params"]["teleop"] = a.teleop;
    c["params"]["map_out"] = a.map_out;
    YAML::Node list(YAML::NodeType::Sequence);
    list.push_back(c);
    auto cfg = dds_client_config("peral_station", a.domain, a.sets, list);
    // Secure: runs as `station` (telemetry only), or `teleop` with --teleop (may send cmd/manual);
    // the page then needs the link with the token printed below.
    apply_secure(cfg, a.secure, a.teleop ? "teleop" : "station");
    if (cfg.dds.security.enabled()) cfg.components[0].params["http_token"] = random_token();
    host::Host h(cfg);
    std::cerr << "peral station: domain " << cfg.domain_id << ", view on http://" << a.bind << ":"
              << a.port << "/"
              << (cfg.dds.security.enabled()
                      ? " (DDS Security: identity " + cfg.dds.security.identity +
                            ", link with token below)"
                      : "")
              << " (Ctrl-C to stop)\n";
    return run_host(h, a.seconds, "peral station");
  });
}

void add_station_command(CLI::App& app, Exit& exit) {
  static StationArgs sa;
  auto* s = app.add_subcommand(
      "station", "Ground station: follow a robot over DDS, browser view on localhost");
  s->add_option("--domain", sa.domain, "DDS domain id (default: $ROS_DOMAIN_ID, else 0)");
  s->add_option("--port", sa.port,
                "HTTP port of the browser view (0: any free port, printed in the log)");
  s->add_option("--bind", sa.bind,
                "Address to serve the view on (default 127.0.0.1: this machine only)");
  s->add_flag("--teleop", sa.teleop, "Accept drive commands from the page (publishes cmd/manual)");
  s->add_option("--map-out", sa.map_out, "Keep the latest map here (.bt; empty: don't)");
  s->add_option("--for", sa.seconds, "Stop after SECONDS (default: Ctrl-C)");
  s->add_option("--set", sa.sets,
                "Override a setting: host.KEY=VALUE (e.g. host.dds.localhost_only=true) or "
                "station.PARAM=VALUE (repeatable)");
  add_secure_options(s, sa.secure, "station, or teleop with --teleop");
  s->callback([&exit] { exit.code = station(sa); });
}

}  // namespace
PERAL_CLI_COMMAND(add_station_command)
}  // namespace peral::cli
