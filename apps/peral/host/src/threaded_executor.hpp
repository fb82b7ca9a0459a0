#pragma once
// System clock: one thread per component (and one for the external endpoints) draining its
// mailbox; the calling thread fires timers by wall time. Components run concurrently, each
// one's callbacks serialized.
#include <functional>
#include <memory>
#include <vector>

#include "peral/host/host.hpp"

namespace peral::host {

struct Slot;
class TimerQueue;
class Supervisor;

class ThreadedExecutor {
 public:
  ThreadedExecutor(const std::vector<std::unique_ptr<Slot>>& slots, Slot& external,
                   TimerQueue& timers, Supervisor& supervisor, std::function<bool()> stopping)
      : slots_(slots),
        external_(external),
        timers_(timers),
        sup_(supervisor),
        stopping_(std::move(stopping)) {}

  /// Run `duration_s` wall seconds (<= 0: until stopping()); joins every thread before returning.
  RunSummary run_for(double duration_s);

 private:
  void start_thread(Slot& s);
  const std::vector<std::unique_ptr<Slot>>& slots_;
  Slot& external_;
  TimerQueue& timers_;
  Supervisor& sup_;
  std::function<bool()> stopping_;
};

}  // namespace peral::host
