#include "supervisor.hpp"

#include "host_clock.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "profiler.hpp"
#include "slot.hpp"

namespace peral::host {

void Supervisor::run_guarded(Slot& s, const std::function<void()>& fn) {
  if (s.failed) return;
  try {
    fn();
  } catch (const std::exception& e) {
    mark_failed(s, e.what());
  } catch (...) {
    mark_failed(s, "unknown exception");
  }
}

void Supervisor::execute(Slot& s, const Job& job) {
  CallbackTimer measure(job.stats, job.posted_ns);
  run_guarded(s, job.fn);
}

void Supervisor::mark_failed(Slot& s, const std::string& what) {
  s.failed = true;
  s.failure = what;
  s.box.clear();
  (s.log ? s.log : log_)->error("component failed: {}", what);
  report(s, DiagLevel::Error, "failed: " + what, {});
  if (stop_on_failure_) stop_("failure: " + s.name);
}

void Supervisor::report(const Slot& s, DiagLevel level, const std::string& text,
                        const std::vector<std::pair<std::string, double>>& counters) {
  report_as(s.name, level, text, counters);
}

void Supervisor::report_as(const std::string& component, DiagLevel level, const std::string& text,
                           const std::vector<std::pair<std::string, double>>& counters) {
  if (!diag_) return;
  auto d = std::make_shared<peral::msg::Diagnostics>();
  d->header(make_header(clock_.now(), component));
  d->component(component);
  d->level(static_cast<std::uint8_t>(level));
  d->text(text);
  for (auto& [k, v] : counters) {
    peral::msg::Counter c;
    c.name(k);
    c.value(v);
    d->counters().push_back(std::move(c));
  }
  diag_->publish(d);
}

}  // namespace peral::host
