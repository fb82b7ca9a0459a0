#pragma once
// `--profile`: per-callback CPU time (the thread's CPU clock around each callback that can take
// long, the steady clock around the short ones: see CallbackTimer), run-time and mailbox-delay
// histograms. One CallbackStats per timer / subscription / start / stop, written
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
  std::uint64_t since_long{0};       ///< calls since the last one that ran >= kShortNs
  std::uint64_t cpu_clock_calls{0};  ///< calls timed with the thread CPU clock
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
///
/// The thread CPU clock is a system call (~0.85 us on this VM, two per callback: ~0.2 s of CPU
/// in a 60 s lockstep run's ~100k callbacks). A callback none of whose last kWindow calls ran
/// kShortNs or longer (an IMU sample, a 100 Hz control step: 1-5 us) is timed by the steady
/// clock alone (vDSO, ~30 ns) and its run time counted as CPU: for a few microseconds the thread
/// is not preempted. Every other call, and every 64th call of such a callback, uses the CPU
/// clock, so a callback that is ever long (the 1 kHz sim step that casts a LiDAR frame every
/// 100th step) is always CPU-timed, and wall time never stands in for a preempted long call
/// except for the first long call after kWindow short ones.
class CallbackTimer {
 public:
  static constexpr std::int64_t kShortNs = 20'000;
  static constexpr std::uint64_t kWindow = 128;

  CallbackTimer(CallbackStats* stats, std::int64_t posted_ns) : s_(stats) {
    if (!s_) return;
    wall0_ = Profiler::steady_ns();
    cpu_clock_ = s_->since_long < kWindow || (s_->calls & 63u) == 0;
    if (cpu_clock_) cpu0_ = Profiler::thread_cpu_ns();
    if (posted_ns > 0) s_->delay.add(wall0_ - posted_ns);
  }
  ~CallbackTimer() {
    if (!s_) return;
    const std::int64_t cpu = cpu_clock_ ? Profiler::thread_cpu_ns() - cpu0_ : 0,
                       wall = Profiler::steady_ns() - wall0_;
    ++s_->calls;
    s_->cpu_ns += cpu_clock_ ? cpu : wall;
    s_->cpu_clock_calls += cpu_clock_;
    s_->wall_ns += wall;
    s_->since_long = wall >= kShortNs ? 0 : s_->since_long + 1;
    s_->run.add(wall);
  }
  CallbackTimer(const CallbackTimer&) = delete;
  CallbackTimer& operator=(const CallbackTimer&) = delete;

 private:
  CallbackStats* s_;
  std::int64_t wall0_{0}, cpu0_{0};
  bool cpu_clock_{false};
};

}  // namespace peral::host
