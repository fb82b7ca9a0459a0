#pragma once
// `--profile`: per-callback CPU time (the thread's CPU clock around each callback), run-time and
// mailbox-delay histograms. One CallbackStats per timer / subscription / start / stop, written
// only by the thread running that component's callbacks, read after the run.
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include "latency_histogram.hpp"
#include "peral/host/profile_report.hpp"

namespace peral::host {

struct CallbackStats {
  std::string component, callback;
  std::uint64_t calls{0};
  std::int64_t cpu_ns{0}, wall_ns{0};
  LatencyHistogram run, delay;
};

class Profiler {
 public:
  /// Stats for one callback of `component` (a repeated label gets "#2", "#3"). Thread-safe;
  /// the pointer stays valid for the profiler's life.
  CallbackStats* add(const std::string& component, const std::string& callback);
  /// Start of the measured span (Host::start).
  void begin();
  struct ComponentName {
    std::string name, type;
  };
  ProfileReport report(const std::vector<ComponentName>& components,
                       std::vector<TopicProfile> topics) const;

  static std::int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  static std::int64_t thread_cpu_ns();
  static std::int64_t process_cpu_ns();

 private:
  mutable std::mutex mu_;
  std::deque<CallbackStats> stats_;  // deque: stable addresses
  std::int64_t wall0_{0}, cpu0_{0};
};

/// Measures one callback into `stats` (null: nothing) from construction to destruction.
class CallbackTimer {
 public:
  CallbackTimer(CallbackStats* stats, std::int64_t posted_ns) : s_(stats) {
    if (!s_) return;
    wall0_ = Profiler::steady_ns();
    cpu0_ = Profiler::thread_cpu_ns();
    if (posted_ns > 0) s_->delay.add(wall0_ - posted_ns);
  }
  ~CallbackTimer() {
    if (!s_) return;
    const std::int64_t cpu = Profiler::thread_cpu_ns() - cpu0_,
                       wall = Profiler::steady_ns() - wall0_;
    ++s_->calls;
    s_->cpu_ns += cpu;
    s_->wall_ns += wall;
    s_->run.add(wall);
  }
  CallbackTimer(const CallbackTimer&) = delete;
  CallbackTimer& operator=(const CallbackTimer&) = delete;

 private:
  CallbackStats* s_;
  std::int64_t wall0_{0}, cpu0_{0};
};

}  // namespace peral::host
