#pragma once
// Sim clock, one thread: run every mailbox dry (components in config order, then the external
// endpoints) before advancing simulated time to the next timer. The same config and seed give
// the same message sequence, as fast as the CPU allows (or paced against the wall clock).
#include <functional>
#include <memory>
#include <vector>

#include "peral/host/host.hpp"

namespace peral::host {

struct Slot;
class TimerQueue;
class HostClock;
class Supervisor;

class LockstepExecutor {
 public:
  LockstepExecutor(const std::vector<std::unique_ptr<Slot>>& slots, Slot& external,
                   TimerQueue& timers, HostClock& clock, Supervisor& supervisor,
                   std::function<bool()> stopping)
      : slots_(slots),
        external_(external),
        timers_(timers),
        clock_(clock),
        sup_(supervisor),
        stopping_(std::move(stopping)) {}

  /// Deliver everything pending without advancing time.
  void drain();
  /// Advance `duration_s` sim seconds (<= 0: until stopping()); `pace` > 0 sleeps so sim time
  /// runs `pace` times the wall clock.
  RunSummary run_for(double duration_s, double pace);

 private:
  const std::vector<std::unique_ptr<Slot>>& slots_;
  Slot& external_;
  TimerQueue& timers_;
  HostClock& clock_;
  Supervisor& sup_;
  std::function<bool()> stopping_;
};

}  // namespace peral::host
