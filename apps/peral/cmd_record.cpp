// record / play: MCAP recordings of a live system (over DDS) and their playback into a host.
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <set>
#include <thread>

#include "commands.hpp"
#include "dds_client.hpp"
#include "peral/host/dds_bridge.hpp"
#include "peral/host/host.hpp"
#include "peral/recording/recordable_types.hpp"

namespace peral::cli {
namespace {

struct RecordArgs {
  std::vector<std::string> topics;
  std::string out;
  int domain{-1};
  double wait{2.0};
  double seconds{0};
  std::uint64_t chunk_size{1 << 20};
  SecureArgs secure;
};

struct PlayArgs {
  std::string file;
  std::string config;
  std::vector<std::string> topics;
  std::vector<std::string> sets;
  int domain{-1};
  double rate{1.0};
  double seconds{0};
  SecureArgs secure;
};

// Topics to record: explicit ones (type from the standard table, else from discovery), or every
// discovered topic of a known type when none are given.
std::vector<std::string> resolve_topics(const RecordArgs& a) {
  std::vector<std::string> specs;
  std::vector<host::DiscoveredTopic> seen;
  bool need_discovery = a.topics.empty();
  for (auto& t : a.topics)
    if (t.find(':') == std::string::npos && !recording::find_known_topic(t)) need_discovery = true;
  if (need_discovery) {
    auto cfg = dds_client_config("peral_record_discovery", a.domain);
    apply_secure(cfg, a.secure, "station");
    host::Host h(cfg);
    h.configure();
    h.start();
    std::this_thread::sleep_for(std::chrono::duration<double>(a.wait));
    seen = h.dds()->discovered();
    h.stop();
  }
  auto discovered_type = [&](const std::string& topic) -> std::string {
    for (auto& d : seen)
      if (d.name == topic && d.writers > 0)
        if (auto* rt = recording::find_recordable(d.dds_type)) return rt->ros2_name;
    return "";
  };
  if (a.topics.empty()) {
    std::set<std::string> names;
    for (auto& d : seen)
      if (d.writers > 0 && recording::find_recordable(d.dds_type)) names.insert(d.name);
    for (auto& n : names) specs.push_back(n + ":" + discovered_type(n));
    return specs;
  }
  for (auto& t : a.topics) {
    if (t.find(':') != std::string::npos || recording::find_known_topic(t)) {
      specs.push_back(t);
      continue;
    }
    auto type = discovered_type(t);
    if (type.empty())
      throw host::ConfigProblem(
          "topic '" + t +
          "' is not a standard PERAL topic and no publisher of it was seen within " +
          std::to_string(a.wait) + " s; give its type as " + t + ":pkg/msg/Type");
    specs.push_back(t + ":" + type);
  }
  return specs;
}

int record(const RecordArgs& a) {
  return guarded([&] {
    host::Host::install_signal_handlers();
    auto specs = resolve_topics(a);
    if (specs.empty()) {
      std::cerr << "error: no topics of a known type seen within " << a.wait
                << " s; name them (peral record odom imu ...)\n";
      return 1;
    }
    auto cfg = dds_client_config("peral_record", a.domain);
    apply_secure(cfg, a.secure, "station");
    host::ComponentConfig c;
    c.name = "recorder";
    c.type = "recorder";
    c.params = YAML::Node(YAML::NodeType::Map);
    c.params["out"] = a.out;
    c.params["chunk_size"] = a.chunk_size;
    for (auto& s : specs) c.params["topics"].push_back(s);
    cfg.components.push_back(c);
    host::Host h(cfg);
    std::cerr << "peral record: " << specs.size() << " topics -> " << a.out
              << " (Ctrl-C to stop)\n";
    return run_host(h, a.seconds, "peral record");
  });
}

int play(const PlayArgs& a) {
  return guarded([&] {
    host::Host::install_signal_handlers();
    host::HostConfig cfg = a.config.empty() ? dds_client_config("peral_play", a.domain)
                                            : host::load_host_config(a.config);
    if (!a.config.empty() && a.domain >= 0) cfg.domain_id = a.domain;
    apply_secure(cfg, a.secure, "robot");  // play publishes recorded telemetry, as the robot did
    host::ComponentConfig c;
    c.name = "player";
    c.type = "player";
    c.params = YAML::Node(YAML::NodeType::Map);
    c.params["file"] = std::filesystem::absolute(a.file).string();
    c.params["rate"] = a.rate;
    for (auto& t : a.topics) c.params["topics"].push_back(t);
    cfg.components.push_back(c);
    for (auto& s : a.sets) host::apply_override(cfg, s);
    host::Host h(cfg);
    return run_host(h, a.seconds, "peral play");
  });
}

void add_record_commands(CLI::App& app, Exit& exit) {
  static RecordArgs ra;
  static PlayArgs pa;
  auto* r = app.add_subcommand(
      "record", "Record live topics over DDS to an MCAP file (ros2msg schemas, CDR)");
  r->add_option("topics", ra.topics,
                "Topics (default: every topic of a known type seen within --wait)");
  r->add_option("--out,-o", ra.out, "Output .mcap file")->required();
  r->add_option("--domain", ra.domain, "DDS domain id (default: $ROS_DOMAIN_ID, else 0)");
  r->add_option("--wait", ra.wait, "Seconds of discovery when topics must be discovered");
  r->add_option("--for", ra.seconds, "Stop after SECONDS (default: Ctrl-C)");
  r->add_option("--chunk-size", ra.chunk_size, "Chunk size in bytes");
  add_secure_options(r, ra.secure, "station");
  r->callback([&exit] { exit.code = record(ra); });
  auto* p = app.add_subcommand(
      "play", "Publish an MCAP recording over DDS, or into a host config (--config)");
  p->add_option("file", pa.file, "Recording (.mcap)")->required()->check(CLI::ExistingFile);
  p->add_option(
      "--config", pa.config,
      "Host YAML to play into (sim clock: recorded instants, as fast as lockstep allows)");
  p->add_option("--topics", pa.topics, "Play only these topics");
  p->add_option("--set", pa.sets, "Override a param of the --config host: COMPONENT.PARAM=VALUE");
  p->add_option("--domain", pa.domain, "DDS domain id");
  p->add_option("--rate", pa.rate, "System clock: playback speed factor");
  p->add_option("--for", pa.seconds, "Stop after SECONDS (default: end of the recording)");
  add_secure_options(p, pa.secure, "robot");
  p->callback([&exit] { exit.code = play(pa); });
}

}  // namespace
PERAL_CLI_COMMAND(add_record_commands)
}  // namespace peral::cli
