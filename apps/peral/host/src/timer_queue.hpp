#pragma once
// Every component timer of a host, ordered by due time (ties: creation order, so lockstep runs
// fire timers in a reproducible order). Thread-safe; the executors pop and re-arm.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <queue>
#include <vector>

#include "mailbox.hpp"

namespace peral::host {

struct Slot;
struct CallbackStats;

struct Timer {
  std::int64_t next{0};    ///< [ns] host time of the next call
  std::uint64_t seq{0};    ///< creation order: tie-break
  std::int64_t period{0};  ///< [ns]
  Slot* slot{nullptr};     ///< whose executor runs it
  std::function<void()> cb;
  CallbackStats* stats{nullptr};  ///< profiling off: null
};

/// The job an executor posts when `t` is due.
Job make_job(const Timer& t);

class TimerQueue {
 public:
  /// Add a timer; `first_due` [ns] arms it now, without it the timer waits for arm_all().
  void add(Slot* slot, std::int64_t period_ns, std::function<void()> cb,
           const std::int64_t* first_due, CallbackStats* stats = nullptr);
  /// Arm every timer at `from_ns` + its period (system clock: wall time at start).
  void arm_all(std::int64_t from_ns);
  /// Lockstep: remove and return the earliest timer due at or before `limit_ns`, else nullptr.
  Timer* pop_due(std::int64_t limit_ns);
  /// Lockstep: put a popped timer back, one period later.
  void rearm(Timer* t);
  /// System clock: sleep until the earliest timer is due, `limit` passes or wake() is called.
  void wait(std::chrono::steady_clock::time_point limit, std::int64_t now_ns);
  /// System clock: hand every timer due at `now_ns` to `fire` and re-arm it; an overrun timer
  /// skips the missed periods instead of bursting.
  void fire_due(std::int64_t now_ns, const std::function<void(Timer&)>& fire);
  void wake() { cv_.notify_all(); }
  std::size_t size() const;

 private:
  struct Later {
    bool operator()(const Timer* a, const Timer* b) const {
      return a->next != b->next ? a->next > b->next : a->seq > b->seq;
    }
  };
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::vector<std::unique_ptr<Timer>> timers_;
  std::priority_queue<Timer*, std::vector<Timer*>, Later> due_;
  std::uint64_t seq_{0};
};

}  // namespace peral::host
