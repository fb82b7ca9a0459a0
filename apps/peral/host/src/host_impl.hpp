#pragma once
// Host internals: the parts (topic registry, timers, executors, supervisor, DDS bridge) and
// the wiring between them. Each part lives in its own file; this struct only connects them.
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "host_clock.hpp"
#include "lockstep_executor.hpp"
#include "logging.hpp"
#include "peral/host/dds_bridge.hpp"
#include "peral/host/host.hpp"
#include "profiler.hpp"
#include "slot.hpp"
#include "supervisor.hpp"
#include "threaded_executor.hpp"
#include "timer_queue.hpp"
#include "topic_registry.hpp"

namespace peral::host {

struct Host::Impl {
  explicit Impl(const HostConfig& cfg);

  /// Most samples one subscription may keep waiting (Qos depth): bounds a host's memory.
  static constexpr int kMaxQueueDepth = 10000;
  /// [s] timer periods a host accepts: 10 us .. 11.6 days.
  static constexpr Range kTimerPeriods{1e-5, 1e6, false, false};
  /// [s] how often the host reports in-process drops (only when they changed).
  static constexpr double kDropReportPeriod = 1.0;

  const HostConfig& cfg;
  bool dry_run{false};
  bool partial{false};              ///< required params may be missing (describe)
  std::uint64_t drops_reported{0};  ///< total drops at the last report
  bool started{false}, stopped{false};
  std::vector<std::unique_ptr<Slot>> slots;  // config order
  Slot external;                             // harness/CLI endpoints
  TopicRegistry topics;
  std::unique_ptr<DdsBridge> bridge;
  std::shared_ptr<spdlog::logger> log = make_logger("host");
  HostClock clock;
  TimerQueue timers;

  std::atomic<bool> shutdown{false};
  std::string shutdown_reason;
  std::mutex reason_mu;

  Supervisor supervisor;
  LockstepExecutor lockstep;
  ThreadedExecutor threaded;
  std::shared_ptr<detail::PublisherBase> diag_pub, clock_pub;
  std::unique_ptr<Profiler> profiler;  // null unless profiling

  /// Profiler stats for a callback of `s` (null when not profiling).
  CallbackStats* stats_for(const Slot* s, const std::string& callback);

  bool stopping() const;
  void request_shutdown(const std::string& reason);
  /// Apply the slot's remaps (nullptr: the host's own topics).
  std::string resolve(const Slot* s, const std::string& topic) const;
  void publish(TopicEntry& t, std::shared_ptr<const void> msg);
  std::shared_ptr<detail::PublisherBase> make_publisher(Slot* s, const std::string& topic,
                                                        const TypeOps& ops, const Qos& qos);
  void make_subscription(Slot* s, const std::string& topic, const TypeOps& ops, const Qos& qos,
                         detail::ErasedCallback cb);
  void add_timer(Slot* s, double period_s, std::function<void()> cb);
  /// Publish the per-topic drop counts on `diagnostics` (component "host") when they changed.
  void report_drops();
  /// Create the DDS writer of `t` once (call with the registry's mutex held).
  void wire_dds_writer(TopicEntry& t, const TypeOps& ops, const Qos& qos);
};

}  // namespace peral::host
