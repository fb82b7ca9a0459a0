#pragma once
// `peral run --profile`: where a run's time goes. CPU time is each callback's thread CPU
// clock; run time and delay (mailbox wait, post -> start) are wall-clock percentiles.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace peral::host {

struct Percentiles {
  double p50{0}, p90{0}, p99{0}, max{0};  ///< [us]
};

struct CallbackProfile {
  std::string component;
  std::string callback;  ///< "timer 10ms", "sub lidar/points", "start", "stop"
  std::uint64_t calls{0};
  double cpu_s{0};    ///< [s] thread CPU time inside the callback
  double wall_s{0};   ///< [s] wall time inside the callback
  Percentiles run;    ///< callback duration
  Percentiles delay;  ///< time waiting in the component's mailbox
};

struct ComponentProfile {
  std::string name, type;
  std::uint64_t calls{0};
  double cpu_s{0};  ///< [s] sum over its callbacks
};

struct TopicProfile {
  std::string topic;
  std::uint64_t published{0};  ///< publish() calls (and samples received from DDS)
  std::uint64_t delivered{0};  ///< subscriber callbacks run
  std::uint64_t dropped{0};    ///< discarded by a full keep-last queue
};

struct ProfileReport {
  double wall_s{0};           ///< [s] from start() to the report
  double process_cpu_s{0};    ///< [s] user + system CPU of the whole process over the same span
  double callbacks_cpu_s{0};  ///< [s] sum over every callback
  std::vector<ComponentProfile> components;  ///< by CPU time, largest first
  std::vector<CallbackProfile> callbacks;    ///< by CPU time, largest first
  std::vector<TopicProfile> topics;          ///< by name
};

/// Human-readable tables (components, callbacks, topics).
void print_profile(std::ostream& os, const ProfileReport& r);
/// JSON when `path` ends in .json, else CSV (one row per component, callback and topic, a
/// `kind` column telling which). Atomic (temp file + rename). Returns false with `why`.
bool write_profile(const std::string& path, const ProfileReport& r, std::string* why);

}  // namespace peral::host
