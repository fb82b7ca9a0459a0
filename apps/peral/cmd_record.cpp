// record / play: MCAP recordings of a live system (over DDS) and their playback into a host.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "dds_client.hpp"
#include "peral/host/dds_bridge.hpp"
#include "peral/host/host.hpp"
#include "peral/recording/mcap_reader.hpp"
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
  std::vector<std::string> sets;  ///< --set host.KEY=VALUE / recorder.PARAM=VALUE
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
  bool info{false};  ///< --info: print what the file holds, don't play
  SecureArgs secure;
};

// A number for a table cell: fixed with `decimals` below 1e6, else 3 significant digits (1.00e+09).
std::string compact(double v, int decimals) {
  std::ostringstream o;
  if (std::abs(v) < 1e6)
    o << std::fixed << std::setprecision(decimals) << v;
  else
    o << std::scientific << std::setprecision(2) << v;
  return o.str();
}

// `peral play FILE --info`: per topic the messages, megabytes and rate over the recording's span
// (log_time), and the file's size per minute; read front to back like a stream reader, so a
// killed recorder's file is summarised up to its last whole chunk.
int info(const std::string& file) {
  recording::McapReader r;
  std::string err;
  if (!r.open(file, &err)) {
    std::cerr << "error: " << err << "\n";
    return 1;
  }
  struct Topic {
    std::uint64_t messages{0}, bytes{0};
    std::uint64_t first{std::numeric_limits<std::uint64_t>::max()}, last{0};  ///< [ns]
  };
  std::map<std::uint16_t, Topic> per;
  std::uint64_t t0 = std::numeric_limits<std::uint64_t>::max(), t1 = 0, total = 0;
  recording::McapMessage m;
  while (r.next(m)) {
    auto& t = per[m.channel_id];
    ++t.messages;
    t.bytes += m.data.size();
    t.first = std::min(t.first, m.log_time);
    t.last = std::max(t.last, m.log_time);
    t0 = std::min(t0, m.log_time);
    t1 = std::max(t1, m.log_time);
    ++total;
  }
  const double span = total > 1 ? 1e-9 * double(t1 - t0) : 0.0;
  const double mb = 1e-6 * double(std::filesystem::file_size(file));
  const auto& st = r.status();
  std::cout << file << ": " << std::fixed << std::setprecision(2) << mb << " MB, " << total
            << " messages over " << span << " s";
  if (span > 0) std::cout << " (" << compact(mb / span * 60.0, 2) << " MB per minute)";
  std::cout << "; "
            << (st.state == recording::McapReadStatus::State::Complete    ? "complete"
                : st.state == recording::McapReadStatus::State::Truncated ? "truncated: " + st.error
                                                                          : "error: " + st.error)
            << "\n";
  // Columns as wide as their widest cell: a file's names and rates come from outside (a
  // recording stamped 1 ns apart reads 1e9 Hz), and a cell wider than its column would run into
  // the next one.
  struct Row {
    std::string topic, type, messages, mb, kb, rate;
  };
  std::vector<Row> rows{{"topic", "type", "messages", "MB", "kB/msg", "rate [Hz]"}};
  for (const auto& [id, t] : per) {
    auto ch = r.channels().find(id);
    Row row;
    row.topic = ch != r.channels().end() ? ch->second.topic : "?";
    row.type = "?";
    if (ch != r.channels().end())
      if (auto s = r.schemas().find(ch->second.schema_id); s != r.schemas().end())
        row.type = s->second.name;
    const double tspan = 1e-9 * double(t.last - t.first);
    row.messages = std::to_string(t.messages);
    row.mb = compact(1e-6 * double(t.bytes), 2);
    row.kb = compact(1e-3 * double(t.bytes) / double(t.messages), 1);
    row.rate = compact(tspan > 0 ? double(t.messages - 1) / tspan : 0.0, 2);
    rows.push_back(std::move(row));
  }
  std::size_t w[6] = {0, 0, 0, 0, 0, 0};
  for (const auto& row : rows) {
    const std::string* c[6] = {&row.topic, &row.type, &row.messages, &row.mb, &row.kb, &row.rate};
    for (int i = 0; i < 6; ++i) w[i] = std::max(w[i], c[i]->size());
  }
  for (const auto& row : rows) {
    const auto col = [](std::size_t n) { return static_cast<int>(n); };
    std::cout << std::left << std::setw(col(w[0] + 2)) << row.topic << std::setw(col(w[1] + 2))
              << row.type << std::right << std::setw(col(w[2])) << row.messages
              << std::setw(col(w[3] + 2)) << row.mb << std::setw(col(w[4] + 2)) << row.kb
              << std::setw(col(w[5] + 2)) << row.rate << "\n";
  }
  return st.state == recording::McapReadStatus::State::Error ? 1 : 0;
}

// Topics to record: explicit ones (type from the standard table, else from discovery), or every
// discovered topic of a known type when none are given.
std::vector<std::string> resolve_topics(const RecordArgs& a) {
  std::vector<std::string> specs;
  std::vector<host::DiscoveredTopic> seen;
  bool need_discovery = a.topics.empty();
  for (auto& t : a.topics)
    if (t.find(':') == std::string::npos && !recording::find_known_topic(t)) need_discovery = true;
  if (need_discovery) {
    std::vector<std::string> host_sets;  // the recorder does not exist yet
    for (auto& s : a.sets)
      if (s.rfind("host.", 0) == 0) host_sets.push_back(s);
    auto cfg = dds_client_config("peral_record_discovery", a.domain, host_sets);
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
    YAML::Node c;
    c["name"] = "recorder";
    c["type"] = "recorder";
    c["params"]["out"] = a.out;
    c["params"]["chunk_size"] = a.chunk_size;
    for (auto& s : specs) c["params"]["topics"].push_back(s);
    YAML::Node list(YAML::NodeType::Sequence);
    list.push_back(c);
    auto cfg = dds_client_config("peral_record", a.domain, a.sets, list);
    apply_secure(cfg, a.secure, "station");
    host::Host h(cfg);
    std::cerr << "peral record: " << specs.size() << " topics -> " << a.out
              << " (Ctrl-C to stop)\n";
    return run_host(h, a.seconds, "peral record");
  });
}

int play(const PlayArgs& a) {
  if (a.info) return info(a.file);
  return guarded([&] {
    host::Host::install_signal_handlers();
    // host.* goes into the parse; COMPONENT.PARAM (the player's too) once the player is added.
    std::vector<std::string> host_sets, component_sets;
    for (auto& s : a.sets) (s.rfind("host.", 0) == 0 ? host_sets : component_sets).push_back(s);
    host::HostConfig cfg = a.config.empty() ? dds_client_config("peral_play", -1, host_sets)
                                            : host::load_host_config(a.config, host_sets);
    apply_domain(cfg, a.domain);
    apply_secure(cfg, a.secure, "robot");  // play publishes recorded telemetry, as the robot did
    host::ComponentConfig c;
    c.name = "player";
    c.type = "player";
    c.params = YAML::Node(YAML::NodeType::Map);
    c.params["file"] = std::filesystem::absolute(a.file).string();
    c.params["rate"] = a.rate;
    for (auto& t : a.topics) c.params["topics"].push_back(t);
    cfg.components.push_back(c);
    for (auto& s : component_sets) host::apply_override(cfg, s);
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
  r->add_option("--set", ra.sets, kSetHelp);
  add_secure_options(r, ra.secure, "station");
  r->callback([&exit] { exit.code = record(ra); });
  auto* p = app.add_subcommand(
      "play", "Publish an MCAP recording over DDS, or into a host config (--config)");
  p->add_option("file", pa.file, "Recording (.mcap)")->required()->check(CLI::ExistingFile);
  p->add_option(
      "--config", pa.config,
      "Host YAML to play into (sim clock: recorded instants, as fast as lockstep allows)");
  p->add_option("--topics", pa.topics, "Play only these topics");
  p->add_option("--set", pa.sets, kSetHelp);
  p->add_option("--domain", pa.domain, "DDS domain id");
  p->add_option("--rate", pa.rate, "System clock: playback speed factor");
  p->add_option("--for", pa.seconds, "Stop after SECONDS (default: end of the recording)");
  p->add_flag("--info", pa.info,
              "Print what the file holds (per topic: messages, MB, rate; MB per minute), don't "
              "play");
  add_secure_options(p, pa.secure, "robot");
  p->callback([&exit] { exit.code = play(pa); });
}

}  // namespace
PERAL_CLI_COMMAND(add_record_commands)
}  // namespace peral::cli
