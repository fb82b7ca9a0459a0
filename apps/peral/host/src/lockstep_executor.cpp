#include "lockstep_executor.hpp"

#include <chrono>
#include <climits>
#include <thread>

#include "host_clock.hpp"
#include "slot.hpp"
#include "supervisor.hpp"
#include "timer_queue.hpp"

namespace peral::host {

void LockstepExecutor::drain() {
  Job job;
  bool any = true;
  while (any) {
    any = false;
    for (auto& s : slots_) {
      while (s->box.try_pop(job)) {
        sup_.execute(*s, job);
        any = true;
      }
    }
    while (external_.box.try_pop(job)) {
      sup_.execute(external_, job);
      any = true;
    }
  }
}

RunSummary LockstepExecutor::run_for(double duration_s, double pace) {
  RunSummary r;
  const auto w0 = std::chrono::steady_clock::now();
  const std::int64_t t0 = clock_.sim_ns();
  const std::int64_t end =
      duration_s > 0 ? t0 + Time::from_sec(duration_s).ns : INT64_MAX;  // <= 0: until shutdown
  drain();
  while (!stopping_()) {
    Timer* t = timers_.pop_due(end);
    if (!t) break;
    clock_.set_sim(t->next);
    if (pace > 0) {
      auto target = w0 + std::chrono::nanoseconds(
                             static_cast<std::int64_t>(static_cast<double>(t->next - t0) / pace));
      std::this_thread::sleep_until(target);
    }
    t->slot->box.post(make_job(*t));
    timers_.rearm(t);
    drain();
  }
  if (!stopping_() && end != INT64_MAX) clock_.set_sim(end);
  r.sim_seconds = Time{clock_.sim_ns() - t0}.sec();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  return r;
}

}  // namespace peral::host
