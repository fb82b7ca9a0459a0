// soak_monitor: watches a running robot process from outside, as a soak test must: its CPU share
// and memory from /proc (`pid`), odometry latency (receive time − `odom` stamp, both on the
// system clock), the control loop's period jitter (`drive/wheels` inter-arrival), frames per
// second, and the last diagnostics counters of every component. Writes a Markdown report
// atomically on stop (and every `report_period`, so a killed soak still leaves one).
#include <cmath>
#include <map>
#include <sstream>

#include "peral/component.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "peral/soak/latency_stats.hpp"
#include "peral/soak/process_sampler.hpp"
#include "peral/util/atomic_file.hpp"
#include "peral/util/number_format.hpp"

namespace peral::soak {

class SoakMonitorComponent : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.param("pid", pid_, "Process id of the robot process to sample (0: none)", "",
              Range::closed(0, 4194304));
    ctx.param("out", out_, "Report file (Markdown), rewritten atomically");
    ctx.param("warmup", warmup_,
              "Memory is judged flat against its level at the end of this warm-up", "s",
              Range::closed(0, 86400.0));
    ctx.param("report_period", report_period_, "Rewrite the report this often", "s",
              Range::closed(0.1, 86400.0));
    ctx.param("frame_rate", frame_rate_, "Expected odom rate (the LiDAR frame rate)", "Hz",
              Range::positive(1e3));
    ctx.subscribe<nav_msgs::msg::Odometry>("odom", [this](const auto& m) {
      const Time now = ctx_->now();
      odom_latency_.add((now - from_msg(m->header().stamp())).sec());
      if (!first_odom_.ns) first_odom_ = now;
      last_odom_ = now;
      ++odom_count_;
    });
    ctx.subscribe<peral::msg::WheelCommand>("drive/wheels", [this](const auto&) {
      const Time now = ctx_->now();
      if (last_wheels_.ns) wheel_period_.add((now - last_wheels_).sec());
      last_wheels_ = now;
    });
    ctx.subscribe<peral::msg::Diagnostics>("diagnostics", [this](const auto& m) {
      auto& d = diag_[m->component()];
      d.level = m->level();
      d.text = m->text();
      for (const auto& c : m->counters()) d.counters[c.name()] = c.value();
    });
    ctx.timer(1.0, [this] { sample(); });
    ctx.timer(report_period_, [this] { write_report(); });
  }

  void start() override { start_ = ctx_->now(); }
  void stop() override {
    sample();
    write_report();
  }

 private:
  struct Diag {
    int level{0};
    std::string text;
    std::map<std::string, double> counters;
  };

  void sample() {
    if (pid_ <= 0) return;
    const auto s = sample_process(pid_);
    if (!s) return;
    const double t = (ctx_->now() - start_).sec();
    if (!first_) first_ = {t, *s};
    last_ = {t, *s};
    peak_rss_ = std::max(peak_rss_, s->rss_mb);
    if (t <= warmup_) rss_at_warmup_ = s->rss_mb;
  }

  void write_report() {
    std::ostringstream r;
    const double dur = (ctx_->now() - start_).sec();
    r << "# Soak report\n\nmonitored for " << util::fixed(dur, 1) << " s\n\n## Robot process\n\n";
    if (first_ && last_ && last_->first > first_->first) {
      const double cpu =
          (last_->second.cpu_s - first_->second.cpu_s) / (last_->first - first_->first);
      r << "| CPU share of one core | peak RSS [MB] | RSS at warm-up end [MB] | RSS now [MB] | "
           "growth after warm-up [MB] | threads |\n"
        << "| --- | --- | --- | --- | --- | --- |\n"
        << "| " << util::fixed(100.0 * cpu, 1) << " % | "
        << util::fixed(last_->second.peak_rss_mb, 1) << " | " << util::fixed(rss_at_warmup_, 1)
        << " | " << util::fixed(last_->second.rss_mb, 1) << " | "
        << util::fixed(last_->second.rss_mb - rss_at_warmup_, 1) << " | " << last_->second.threads
        << " |\n\n";
    } else {
      r << "(no /proc samples: pid " << pid_ << ")\n\n";
    }
    const auto ol = odom_latency_.percentiles(), wp = wheel_period_.percentiles();
    const double odom_span = (last_odom_ - first_odom_).sec();
    const double expected = odom_span * frame_rate_ + 1.0;
    r << "## Timing (received over DDS on loopback)\n\n| series | count | p50 | p90 | p99 | max "
         "|\n| --- | --- | --- | --- | --- | --- |\n"
      << "| odom latency [ms] (receive − stamp) | " << ol.count << " | "
      << util::fixed(1e3 * ol.p50, 1) << " | " << util::fixed(1e3 * ol.p90, 1) << " | "
      << util::fixed(1e3 * ol.p99, 1) << " | " << util::fixed(1e3 * ol.max, 1) << " |\n"
      << "| control loop period [ms] (drive/wheels) | " << wp.count << " | "
      << util::fixed(1e3 * wp.p50, 2) << " | " << util::fixed(1e3 * wp.p90, 2) << " | "
      << util::fixed(1e3 * wp.p99, 2) << " | " << util::fixed(1e3 * wp.max, 2) << " |\n\n"
      << "odom messages: " << odom_count_ << " of " << util::fixed(expected, 0) << " expected at "
      << util::fixed(frame_rate_, 0) << " Hz over their span (missing: "
      << util::fixed(std::max(0.0, expected - static_cast<double>(odom_count_)), 0) << ")\n\n";
    r << "## Components (last diagnostics)\n\n| component | level | text | counters |\n| --- | --- "
         "| --- | --- |\n";
    for (const auto& [name, d] : diag_) {
      r << "| " << name << " | " << d.level << " | " << d.text << " | ";
      for (const auto& [k, v] : d.counters)
        r << k << "=" << util::fixed(v, v == std::floor(v) ? 0 : 3) << " ";
      r << "|\n";
    }
    if (!out_.empty()) util::write_file_atomic(out_, r.str());
    report_text_ = r.str();
  }

  Context* ctx_{nullptr};
  int pid_{0};
  std::string out_, report_text_;
  double warmup_{60.0}, report_period_{10.0}, frame_rate_{10.0};
  Time start_{}, first_odom_{}, last_odom_{}, last_wheels_{};
  LatencyStats odom_latency_, wheel_period_;
  std::uint64_t odom_count_{0};
  std::optional<std::pair<double, ProcessSample>> first_, last_;
  double peak_rss_{0}, rss_at_warmup_{0};
  std::map<std::string, Diag> diag_;
};

}  // namespace peral::soak

PERAL_REGISTER_COMPONENT(peral::soak::SoakMonitorComponent, "soak_monitor",
                         "Watches a robot process from outside: CPU, memory, odom latency, "
                         "control-loop jitter, diagnostics")
