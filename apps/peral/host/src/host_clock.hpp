#pragma once
// Host time: simulated nanoseconds advanced by the lockstep executor, or the system clock.
#include <atomic>
#include <chrono>
#include <cstdint>

#include "peral/time.hpp"

namespace peral::host {

class HostClock {
 public:
  explicit HostClock(bool sim) : sim_(sim) {}
  bool sim() const { return sim_; }
  Time now() const { return sim_ ? Time{sim_ns_.load()} : Time{wall_ns()}; }
  /// Lockstep only: move simulated time (never read by the system clock).
  void set_sim(std::int64_t ns) { sim_ns_ = ns; }
  std::int64_t sim_ns() const { return sim_ns_.load(); }

  static std::int64_t wall_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }

 private:
  bool sim_;
  std::atomic<std::int64_t> sim_ns_{0};
};

}  // namespace peral::host
