#include "threaded_executor.hpp"

#include <algorithm>
#include <chrono>

#include "host_clock.hpp"
#include "slot.hpp"
#include "supervisor.hpp"
#include "timer_queue.hpp"

namespace peral::host {

void ThreadedExecutor::start_thread(Slot& s) {
  s.box.reopen();
  s.thread = std::thread([this, sp = &s] {
    Job job;
    while (sp->box.wait_pop(job)) sup_.execute(*sp, job);
  });
}

RunSummary ThreadedExecutor::run_for(double duration_s) {
  RunSummary r;
  const auto w0 = std::chrono::steady_clock::now();
  for (auto& s : slots_) start_thread(*s);
  start_thread(external_);
  const bool forever = duration_s <= 0;
  const auto deadline = w0 + std::chrono::nanoseconds(Time::from_sec(std::max(0.0, duration_s)).ns);
  while (!stopping_()) {
    auto wake =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(50);  // re-check stopping_
    if (!forever) wake = std::min(wake, deadline);
    timers_.wait(wake, HostClock::wall_ns());
    timers_.fire_due(HostClock::wall_ns(), [](Timer& t) { t.slot->box.post(make_job(t)); });
    if (!forever && std::chrono::steady_clock::now() >= deadline) break;
  }
  for (auto& s : slots_) s->box.close();
  external_.box.close();
  for (auto& s : slots_)
    if (s->thread.joinable()) s->thread.join();
  if (external_.thread.joinable()) external_.thread.join();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  r.sim_seconds = r.wall_seconds;
  return r;
}

}  // namespace peral::host
