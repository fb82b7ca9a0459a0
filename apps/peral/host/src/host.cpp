// Host: wires the parts (host_impl.hpp lists them) and runs the component life cycle.
#include "peral/host/host.hpp"

#include <algorithm>
#include <sstream>

#include "config_locator.hpp"
#include "context_impl.hpp"
#include "host_impl.hpp"
#include "local_publisher.hpp"
#include "param_binder.hpp"
#include "peral/convert.hpp"
#include "peral/msgs.hpp"
#include "seeding.hpp"
#include "signals.hpp"

namespace peral::host {

Host::Impl::Impl(const HostConfig& c)
    : cfg(c),
      clock(c.sim_clock),
      supervisor(clock, c.on_failure == "stop", log,
                 [this](const std::string& r) { request_shutdown(r); }),
      lockstep(slots, external, timers, clock, supervisor, [this] { return stopping(); }),
      threaded(slots, external, timers, supervisor, [this] { return stopping(); }),
      profiler(c.profile.enabled ? std::make_unique<Profiler>() : nullptr) {}

CallbackStats* Host::Impl::stats_for(const Slot* s, const std::string& callback) {
  return profiler ? profiler->add(s ? s->name : "host", callback) : nullptr;
}

bool Host::Impl::stopping() const {
  return shutdown || signals::received() > 0;
}

void Host::Impl::request_shutdown(const std::string& reason) {
  {
    std::lock_guard lk(reason_mu);
    if (shutdown_reason.empty()) shutdown_reason = reason;
  }
  shutdown = true;
  timers.wake();
}

std::string Host::Impl::resolve(const Slot* s, const std::string& topic) const {
  if (!s) return topic;
  auto it = s->cfg.remaps.find(topic);
  return it == s->cfg.remaps.end() ? topic : it->second;
}

void Host::Impl::publish(TopicEntry& t, std::shared_ptr<const void> msg) {
  TopicRegistry::deliver(t, msg);
  if (bridge && t.dds_writer) bridge->write(t.name, msg.get());
}

void Host::Impl::wire_dds_writer(TopicEntry& t, const TypeOps& ops, const Qos& qos) {
  if (!bridge || t.dds_writer) return;
  bridge->add_writer(t.name, ops, qos);
  t.dds_writer = true;
}

std::shared_ptr<detail::PublisherBase> Host::Impl::make_publisher(Slot* s,
                                                                  const std::string& topic_in,
                                                                  const TypeOps& ops,
                                                                  const Qos& qos) {
  std::string topic = resolve(s, topic_in);
  std::lock_guard lk(topics.mutex());
  auto& t = topics.entry(topic, ops, qos, s ? s->name : "host");
  t.publishers.push_back(s ? s->name : "host");
  wire_dds_writer(t, ops, qos);
  return std::make_shared<LocalPublisher>(this, &t);
}

void Host::Impl::make_subscription(Slot* s, const std::string& topic_in, const TypeOps& ops,
                                   const Qos& qos, detail::ErasedCallback cb) {
  std::string topic = resolve(s, topic_in);
  std::lock_guard lk(topics.mutex());
  if (started && s != &external)
    throw std::runtime_error("subscribe after start is not supported (topic " + topic + ")");
  if (qos.depth < 1 || qos.depth > kMaxQueueDepth)
    throw ConfigError("topic " + topic,
                      "subscription to '" + topic + "': QoS depth must be in [1, " +
                          std::to_string(kMaxQueueDepth) + "], got " + std::to_string(qos.depth));
  auto& t = topics.entry(topic, ops, qos, s->name);
  t.add_subscriber({s, std::make_shared<const detail::ErasedCallback>(std::move(cb)),
                    stats_for(s, "sub " + topic), static_cast<std::size_t>(qos.depth)});
  t.subscribers.push_back(s->name);
  if (bridge && !t.dds_reader) {
    TopicEntry* tp = &t;
    bridge->add_reader(topic, ops, qos,
                       [tp](std::shared_ptr<const void> m) { TopicRegistry::deliver(*tp, m); });
    t.dds_reader = true;
  }
}

void Host::Impl::add_timer(Slot* s, double period_s, std::function<void()> cb) {
  // Bounded both ways: a period of 1e-12 s never lets a lockstep run advance, one of 1e12 s
  // overflows the nanosecond clock. Components bound their rate params tighter (Range).
  if (!kTimerPeriods.contains(period_s))
    throw std::invalid_argument("timer period " + kTimerPeriods.violation(period_s, "s") +
                                " (a rate or period param out of bounds?)");
  if (dry_run) return;
  // Sim clock, or added while running: armed now. System clock before start: armed by start().
  const bool arm = started || cfg.sim_clock;
  const std::int64_t period = Time::from_sec(period_s).ns;
  const std::int64_t first = clock.now().ns + period;
  std::ostringstream label;
  label << "timer " << period_s * 1e3 << "ms";
  timers.add(s, period, std::move(cb), arm ? &first : nullptr, stats_for(s, label.str()));
}

void Host::Impl::report_drops() {
  // Only when something changed: a run without drops publishes nothing extra.
  const auto drops = topics.drops();
  std::uint64_t total = 0;
  for (const auto& d : drops) total += d.dropped;
  if (total == drops_reported) return;
  drops_reported = total;
  bool reliable = false;
  std::string text = "in-process keep-last drops (slow subscribers):";
  std::vector<std::pair<std::string, double>> counters;
  for (const auto& d : drops) {
    if (!d.dropped) continue;
    reliable = reliable || d.kind != Qos::Kind::Sensor;
    text += " " + d.topic + " " + std::to_string(d.dropped) + " (" + Qos{d.kind, 1}.name() + ")";
    counters.emplace_back("dropped/" + d.topic, static_cast<double>(d.dropped));
  }
  // Sensor topics drop by design; a reliable topic dropping means a subscriber cannot keep up.
  supervisor.report_as("host", reliable ? DiagLevel::Warn : DiagLevel::Ok, text, counters);
}

Host::Host(HostConfig cfg) : cfg_(std::move(cfg)), impl_(std::make_unique<Impl>(cfg_)) {
  impl_->external.name = "external";
  impl_->external.log = make_logger("external");
  plugins_ = std::make_unique<PluginLoader>(cfg_.plugin_path);
}

Host::~Host() {
  stop();
  // Components die before their libraries are unloaded (plugins_ outlives slots).
  impl_->bridge.reset();
  for (auto& s : impl_->slots) s->comp.reset();
  impl_.reset();
}

void Host::configure(bool dry_run, bool partial) {
  impl_->dry_run = dry_run;
  impl_->partial = partial;
  if (!dry_run && cfg_.dds.enabled && !impl_->bridge)
    impl_->bridge = std::make_unique<DdsBridge>(cfg_.domain_id, cfg_.dds, cfg_.name);
  if (!impl_->diag_pub) {
    impl_->diag_pub = impl_->make_publisher(nullptr, "diagnostics",
                                            type_ops<peral::msg::Diagnostics>(), Qos::state(50));
    impl_->supervisor.set_diagnostics(impl_->diag_pub);
    impl_->add_timer(&impl_->external, Impl::kDropReportPeriod, [this] { impl_->report_drops(); });
    if (cfg_.sim_clock) {
      impl_->clock_pub =
          impl_->make_publisher(nullptr, "clock", type_ops<peral::msg::Clock>(), Qos::sensor(1));
      impl_->add_timer(&impl_->external, cfg_.clock_period, [this] {
        peral::msg::Clock c;
        c.clock(to_msg(now()));
        impl_->clock_pub->publish(std::make_shared<const peral::msg::Clock>(c));
      });
    }
  }
  for (const auto& c : cfg_.components) add_component(c);
}

void Host::add_component(const ComponentConfig& c) {
  const ConfigLocator locate(cfg_.source);
  for (auto& s : impl_->slots)
    if (s->name == c.name)
      throw ConfigProblem(locate.component(c) + ": duplicate component name '" + c.name + "'");
  const ComponentInfo* info;
  try {
    info = &plugins_->load(c.type);
  } catch (const std::exception& e) {
    throw ConfigProblem(locate.component(c) + ".type: " + e.what());
  }
  auto s = std::make_unique<Slot>();
  s->name = c.name;
  s->type = c.type;
  s->cfg = c;
  s->log = make_logger(c.name);
  s->seed = component_seed(cfg_.seed, c.name);
  s->ctx = std::make_unique<ContextImpl>(impl_.get(), s.get());
  s->comp.reset(info->create());
  Slot* sp = s.get();
  impl_->slots.push_back(std::move(s));
  try {
    sp->comp->configure(*sp->ctx);
    ParamBinder(c.params, !impl_->partial)
        .reject_undeclared(sp->params, c.type);  // every key given was declared
  } catch (const ConfigError& e) {
    impl_->slots.pop_back();
    throw ConfigProblem(locate.param(c, e.key()) + ": " + e.what());
  } catch (const std::exception& e) {
    impl_->slots.pop_back();
    throw ConfigProblem(locate.component(c) + ": configure failed: " + e.what());
  }
}

void Host::start() {
  if (impl_->started) return;
  if (!cfg_.sim_clock) impl_->timers.arm_all(HostClock::wall_ns());
  impl_->started = true;
  if (impl_->profiler) impl_->profiler->begin();
  for (auto& s : impl_->slots)
    impl_->supervisor.execute(
        *s, Job{[&] { s->comp->start(); }, impl_->stats_for(s.get(), "start"), 0});
}

RunSummary Host::run_for(double duration_s) {
  if (!impl_->started) start();
  RunSummary r = cfg_.sim_clock ? impl_->lockstep.run_for(duration_s, cfg_.pace)
                                : impl_->threaded.run_for(duration_s);
  if (signals::received())
    r.stop_reason = "signal";
  else if (impl_->shutdown)
    r.stop_reason = impl_->shutdown_reason;
  else
    r.stop_reason = "duration";
  for (auto& s : impl_->slots)
    if (s->failed) r.failed.push_back(s->name);
  return r;
}

void Host::spin() {
  if (cfg_.sim_clock) impl_->lockstep.drain();
}

void Host::stop() {
  if (!impl_ || impl_->stopped || !impl_->started) return;
  impl_->stopped = true;
  if (cfg_.sim_clock) impl_->lockstep.drain();
  for (auto it = impl_->slots.rbegin(); it != impl_->slots.rend(); ++it) {
    Slot& s = **it;
    CallbackTimer measure(impl_->stats_for(&s, "stop"), 0);
    try {
      s.comp->stop();
    } catch (const std::exception& e) {
      s.log->error("stop() threw: {}", e.what());
    }
  }
  if (!cfg_.profile.path.empty()) {
    std::string why;
    if (!write_profile(cfg_.profile.path, profile(), &why))
      impl_->log->error("profile not written: {}", why);
  }
}

ProfileReport Host::profile() const {
  if (!impl_->profiler) return {};
  std::vector<Profiler::ComponentName> names;
  for (auto& s : impl_->slots) names.push_back({s->name, s->type});
  return impl_->profiler->report(names, impl_->topics.counters());
}

Time Host::now() const {
  return impl_->clock.now();
}

std::vector<ComponentStatus> Host::status() const {
  std::vector<ComponentStatus> out;
  for (auto& s : impl_->slots) out.push_back({s->name, s->type, s->failed.load(), s->failure});
  return out;
}

bool Host::failed(const std::string& name) const {
  for (auto& s : impl_->slots)
    if (s->name == name) return s->failed;
  return false;
}

std::vector<ParamDecl> Host::params_of(const std::string& name) const {
  for (auto& s : impl_->slots)
    if (s->name == name) return s->params;
  return {};
}

std::vector<Host::TopicInfo> Host::topics() const {
  return impl_->topics.info();
}

std::vector<TopicProfile> Host::topic_counters() const {
  return impl_->topics.counters();
}

void Host::publish_external(const std::string& topic, const TypeOps& ops, const Qos& qos,
                            std::shared_ptr<const void> msg) {
  TopicEntry* t;
  {
    std::lock_guard lk(impl_->topics.mutex());
    t = &impl_->topics.entry(topic, ops, qos, "external");
    impl_->wire_dds_writer(*t, ops, qos);
  }
  impl_->publish(*t, std::move(msg));
}

void Host::subscribe_external(const std::string& topic, const TypeOps& ops, const Qos& qos,
                              detail::ErasedCallback cb) {
  impl_->make_subscription(&impl_->external, topic, ops, qos, std::move(cb));
}

DdsBridge* Host::dds() {
  return impl_->bridge.get();
}

void Host::install_signal_handlers() {
  signals::install();
}

bool Host::signal_received() {
  return signals::received() > 0;
}

}  // namespace peral::host
