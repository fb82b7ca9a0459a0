#pragma once
// The runtime host: loads component plugins from a HostConfig, wires their topics (in-process
// shared_ptr delivery + Fast DDS for other processes), runs their callbacks serialized per
// component, in lockstep on the sim clock or concurrently on the system clock.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "peral/context.hpp"
#include "peral/host/host_config.hpp"
#include "peral/host/plugin_loader.hpp"
#include "peral/host/profile_report.hpp"

namespace peral::host {

struct RunSummary {
  double sim_seconds{0};    ///< host time advanced during run_for [s]
  double wall_seconds{0};   ///< [s]
  std::string stop_reason;  ///< "duration", "signal", "shutdown: <reason>", "failure: <component>"
  std::vector<std::string> failed;  ///< components marked failed
};

struct ComponentStatus {
  std::string name, type;
  bool failed{false};
  std::string failure;
};

class Host {
 public:
  explicit Host(HostConfig cfg);
  ~Host();
  Host(const Host&) = delete;
  Host& operator=(const Host&) = delete;

  /// Load and configure every component of the config. Throws ConfigProblem naming file, line
  /// and key. With dry_run the components only declare (nothing opened, no DDS).
  /// A dry run (`peral check`) validates exactly as a real one does (every param bound and
  /// range-checked, required ones included) but opens nothing. `partial`: required params may
  /// be missing (`peral components describe`, which has no config).
  void configure(bool dry_run = false, bool partial = false);
  /// Add one more component (configured at once); for the test harness and tools.
  void add_component(const ComponentConfig& c);
  void start();
  /// Sim clock: lockstep until `duration_s` more sim seconds. System clock: wall time
  /// (duration_s <= 0: until a signal or a shutdown request). Stops early on signal/shutdown.
  RunSummary run_for(double duration_s);
  /// Sim clock: deliver all pending messages without advancing time.
  void spin();
  /// Stop components in reverse order (each stop() runs, guarded). Idempotent.
  void stop();

  Time now() const;
  const HostConfig& config() const { return cfg_; }
  PluginLoader& plugins() { return *plugins_; }
  std::vector<ComponentStatus> status() const;
  bool failed(const std::string& name) const;
  /// Declared params of a configured component (for describe).
  std::vector<ParamDecl> params_of(const std::string& name) const;
  /// Topics as (name, type, qos, publishers, subscribers) for the README table and `peral check`.
  struct TopicInfo {
    std::string name, type, qos;
    std::vector<std::string> publishers, subscribers;
  };
  std::vector<TopicInfo> topics() const;
  /// Per topic since construction: published, delivered, dropped by full keep-last queues
  /// (counted with or without profiling).
  std::vector<TopicProfile> topic_counters() const;
  /// With `profile.enabled`: CPU and latency per callback, counts per topic, since start().
  /// Empty otherwise. stop() also writes it to `profile.path` when set.
  ProfileReport profile() const;

  /// Endpoints outside any component (harness, CLI echo, experiment runner). Callbacks run
  /// serialized on the host's external executor.
  void publish_external(const std::string& topic, const TypeOps& ops, const Qos& qos,
                        std::shared_ptr<const void> msg);
  void subscribe_external(const std::string& topic, const TypeOps& ops, const Qos& qos,
                          detail::ErasedCallback cb);
  class DdsBridge* dds();

  /// SIGINT/SIGTERM set a flag every running host watches; a second signal exits at once.
  static void install_signal_handlers();
  static bool signal_received();

  struct Impl;

 private:
  HostConfig cfg_;
  std::unique_ptr<PluginLoader> plugins_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace peral::host
