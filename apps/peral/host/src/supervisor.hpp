#pragma once
// Runs component callbacks guarded: an exception marks the component failed (logged with its
// name, reported on `diagnostics` at ERROR, its mailbox cleared) and, with `on_failure: stop`,
// asks the host to stop. Also publishes components' own diagnostics.
#include <spdlog/logger.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mailbox.hpp"
#include "peral/context.hpp"

namespace peral::host {

struct Slot;
class HostClock;

class Supervisor {
 public:
  using StopFn = std::function<void(const std::string& reason)>;
  Supervisor(const HostClock& clock, bool stop_on_failure, std::shared_ptr<spdlog::logger> log,
             StopFn stop)
      : clock_(clock),
        stop_on_failure_(stop_on_failure),
        log_(std::move(log)),
        stop_(std::move(stop)) {}

  /// The `diagnostics` publisher (created by the host once topics exist).
  void set_diagnostics(std::shared_ptr<detail::PublisherBase> pub) { diag_ = std::move(pub); }
  void run_guarded(Slot& s, const std::function<void()>& fn);
  /// Run a mailbox job guarded, measured when it carries profiler stats.
  void execute(Slot& s, const Job& job);
  void mark_failed(Slot& s, const std::string& what);
  void report(const Slot& s, DiagLevel level, const std::string& text,
              const std::vector<std::pair<std::string, double>>& counters);
  /// The same for a reporter that is not a component (the host itself).
  void report_as(const std::string& component, DiagLevel level, const std::string& text,
                 const std::vector<std::pair<std::string, double>>& counters);

 private:
  const HostClock& clock_;
  bool stop_on_failure_;
  std::shared_ptr<spdlog::logger> log_;
  StopFn stop_;
  std::shared_ptr<detail::PublisherBase> diag_;
};

}  // namespace peral::host
