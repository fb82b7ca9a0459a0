#include "peral/host/profile_report.hpp"

#include <cstdio>
#include <iomanip>
#include <sstream>
#include <vector>

#include "peral/util/atomic_file.hpp"

namespace peral::host {
namespace {

std::string fmt(double v, int prec) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v;
  return s.str();
}
std::string pct(const Percentiles& p) {
  return fmt(p.p50, 1) + " / " + fmt(p.p90, 1) + " / " + fmt(p.p99, 1) + " / " + fmt(p.max, 1);
}
std::string json_str(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
      continue;
    }
    out += c;
  }
  return out + "\"";
}
std::string json_pct(const Percentiles& p) {
  return "{\"p50_us\": " + fmt(p.p50, 3) + ", \"p90_us\": " + fmt(p.p90, 3) +
         ", \"p99_us\": " + fmt(p.p99, 3) + ", \"max_us\": " + fmt(p.max, 3) + "}";
}

bool write_json(std::ostream& o, const ProfileReport& r) {
  o << "{\n  \"wall_s\": " << fmt(r.wall_s, 6)
    << ",\n  \"process_cpu_s\": " << fmt(r.process_cpu_s, 6)
    << ",\n  \"callbacks_cpu_s\": " << fmt(r.callbacks_cpu_s, 6) << ",\n  \"components\": [";
  for (std::size_t i = 0; i < r.components.size(); ++i) {
    const auto& c = r.components[i];
    o << (i ? "," : "") << "\n    {\"name\": " << json_str(c.name)
      << ", \"type\": " << json_str(c.type) << ", \"calls\": " << c.calls
      << ", \"cpu_s\": " << fmt(c.cpu_s, 6) << "}";
  }
  o << "\n  ],\n  \"callbacks\": [";
  for (std::size_t i = 0; i < r.callbacks.size(); ++i) {
    const auto& c = r.callbacks[i];
    o << (i ? "," : "") << "\n    {\"component\": " << json_str(c.component)
      << ", \"callback\": " << json_str(c.callback) << ", \"calls\": " << c.calls
      << ", \"cpu_s\": " << fmt(c.cpu_s, 6) << ", \"wall_s\": " << fmt(c.wall_s, 6)
      << ", \"run\": " << json_pct(c.run) << ", \"delay\": " << json_pct(c.delay) << "}";
  }
  o << "\n  ],\n  \"topics\": [";
  for (std::size_t i = 0; i < r.topics.size(); ++i) {
    const auto& t = r.topics[i];
    o << (i ? "," : "") << "\n    {\"topic\": " << json_str(t.topic)
      << ", \"published\": " << t.published << ", \"delivered\": " << t.delivered
      << ", \"dropped\": " << t.dropped << "}";
  }
  o << "\n  ]\n}\n";
  return bool(o);
}

constexpr const char* kCsvHeader =
    "kind,component,name,calls,cpu_s,wall_s,run_p50_us,run_p90_us,run_p99_us,run_max_us,"
    "delay_p50_us,delay_p90_us,delay_p99_us,delay_max_us,published,delivered,dropped";
constexpr std::size_t kCsvColumns = 17;

// One CSV row padded to every column (names are component/topic names: no commas or quotes).
void csv_row(std::ostream& o, std::vector<std::string> cells) {
  cells.resize(kCsvColumns);
  for (std::size_t i = 0; i < cells.size(); ++i) o << (i ? "," : "") << cells[i];
  o << "\n";
}

bool write_csv(std::ostream& o, const ProfileReport& r) {
  o << kCsvHeader << "\n";
  csv_row(o, {"process", "", "", "", fmt(r.process_cpu_s, 6), fmt(r.wall_s, 6)});
  for (const auto& c : r.components)
    csv_row(o, {"component", c.name, c.type, std::to_string(c.calls), fmt(c.cpu_s, 6)});
  for (const auto& c : r.callbacks)
    csv_row(o, {"callback", c.component, c.callback, std::to_string(c.calls), fmt(c.cpu_s, 6),
                fmt(c.wall_s, 6), fmt(c.run.p50, 3), fmt(c.run.p90, 3), fmt(c.run.p99, 3),
                fmt(c.run.max, 3), fmt(c.delay.p50, 3), fmt(c.delay.p90, 3), fmt(c.delay.p99, 3),
                fmt(c.delay.max, 3)});
  for (const auto& t : r.topics)
    csv_row(o,
            {"topic", "", t.topic, "", "", "", "", "", "", "", "", "", "", "",
             std::to_string(t.published), std::to_string(t.delivered), std::to_string(t.dropped)});
  return bool(o);
}

}  // namespace

void print_profile(std::ostream& os, const ProfileReport& r) {
  auto share = [&](double cpu) {
    return r.process_cpu_s > 0 ? fmt(100.0 * cpu / r.process_cpu_s, 1) : "-";
  };
  os << "profile: " << fmt(r.wall_s, 2) << " s wall, process CPU " << fmt(r.process_cpu_s, 2)
     << " s, in callbacks " << fmt(r.callbacks_cpu_s, 2) << " s (" << share(r.callbacks_cpu_s)
     << " %; the rest: DDS threads, executors, start-up)\n\n";
  os << std::left << std::setw(22) << "component" << std::setw(16) << "type" << std::right
     << std::setw(10) << "calls" << std::setw(11) << "CPU [s]" << std::setw(8) << "CPU %"
     << "\n";
  for (const auto& c : r.components)
    os << std::left << std::setw(22) << c.name << std::setw(16) << c.type << std::right
       << std::setw(10) << c.calls << std::setw(11) << fmt(c.cpu_s, 3) << std::setw(8)
       << share(c.cpu_s) << "\n";
  os << "\n"
     << std::left << std::setw(22) << "component" << std::setw(28) << "callback" << std::right
     << std::setw(9) << "calls" << std::setw(10) << "CPU [s]"
     << "   run p50/p90/p99/max [us]      delay p50/p90/p99/max [us]\n";
  for (const auto& c : r.callbacks)
    os << std::left << std::setw(22) << c.component << std::setw(28) << c.callback << std::right
       << std::setw(9) << c.calls << std::setw(10) << fmt(c.cpu_s, 3) << "   " << std::left
       << std::setw(30) << pct(c.run) << " " << pct(c.delay) << "\n";
  os << "\n"
     << std::left << std::setw(28) << "topic" << std::right << std::setw(12) << "published"
     << std::setw(12) << "delivered" << std::setw(10) << "dropped"
     << "\n";
  for (const auto& t : r.topics)
    os << std::left << std::setw(28) << t.topic << std::right << std::setw(12) << t.published
       << std::setw(12) << t.delivered << std::setw(10) << t.dropped << "\n";
}

bool write_profile(const std::string& path, const ProfileReport& r, std::string* why) {
  const bool json = path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
  return util::write_atomically(
      path, [&](std::ostream& o) { return json ? write_json(o, r) : write_csv(o, r); }, why);
}

}  // namespace peral::host
