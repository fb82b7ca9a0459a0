#include "peral/host/host.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <map>
#include <mutex>
#include <queue>
#include <thread>
#include <unistd.h>

#include "mailbox.hpp"
#include "peral/convert.hpp"
#include "peral/host/dds_bridge.hpp"
#include "peral/msgs.hpp"

namespace peral::host {
namespace {

std::atomic<int> g_signals{0};

void on_signal(int) {
  if (g_signals.fetch_add(1) >= 1) _exit(130);  // second Ctrl-C: leave now
}

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

std::shared_ptr<spdlog::sinks::sink> shared_sink() {
  static auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  return sink;
}
spdlog::level::level_enum log_level() {
  const char* env = std::getenv("PERAL_LOG_LEVEL");
  return env ? spdlog::level::from_str(env) : spdlog::level::info;
}
std::shared_ptr<spdlog::logger> make_logger(const std::string& name) {
  auto l = std::make_shared<spdlog::logger>(name, shared_sink());
  l->set_level(log_level());
  l->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
  return l;
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

struct Slot;

struct Subscriber {
  Slot* slot;
  std::shared_ptr<const detail::ErasedCallback> cb;  // shared: queued deliveries outlive list growth
};

struct TopicEntry {
  std::string name;
  const TypeOps* ops{nullptr};
  Qos qos;
  std::vector<Subscriber> subs;
  std::vector<std::string> publishers, subscribers;
  bool dds_writer{false}, dds_reader{false};
};

struct Timer {
  std::int64_t next;
  std::uint64_t seq;
  std::int64_t period;
  Slot* slot;
  std::function<void()> cb;
};
struct TimerLater {
  bool operator()(const Timer* a, const Timer* b) const {
    return a->next != b->next ? a->next > b->next : a->seq > b->seq;
  }
};

struct Slot {
  std::string name, type;
  ComponentConfig cfg;
  std::unique_ptr<Component> comp;
  std::unique_ptr<Context> ctx;
  Mailbox box;
  std::thread thread;
  std::atomic<bool> failed{false};
  std::string failure;
  std::vector<ParamDecl> params;
  std::shared_ptr<spdlog::logger> log;
  std::uint64_t seed{0};
};

struct Host::Impl {
  Host* self{nullptr};
  bool dry_run{false};
  bool configuring{true};
  bool started{false}, stopped{false};
  std::vector<std::unique_ptr<Slot>> slots;  // config order
  Slot external;                             // harness/CLI endpoints
  std::map<std::string, TopicEntry> topics;
  std::mutex topics_mu;
  std::unique_ptr<DdsBridge> bridge;
  std::shared_ptr<spdlog::logger> log = make_logger("host");

  // clock
  std::atomic<std::int64_t> sim_now{0};
  std::int64_t wall_start{0};

  // timers
  std::vector<std::unique_ptr<Timer>> timers;
  std::priority_queue<Timer*, std::vector<Timer*>, TimerLater> due;
  std::mutex timers_mu;
  std::condition_variable timers_cv;
  std::uint64_t timer_seq{0};

  std::atomic<bool> shutdown{false};
  std::string shutdown_reason;
  std::mutex reason_mu;

  std::shared_ptr<detail::PublisherBase> diag_pub, clock_pub;

  Time now() const {
    if (self->cfg_.sim_clock) return Time{sim_now.load()};
    return Time{wall_ns()};
  }

  void request_shutdown(const std::string& reason) {
    std::lock_guard lk(reason_mu);
    if (shutdown_reason.empty()) shutdown_reason = reason;
    shutdown = true;
    timers_cv.notify_all();
  }

  std::string resolve(const Slot* s, const std::string& topic) const {
    if (!s) return topic;
    auto it = s->cfg.remaps.find(topic);
    return it == s->cfg.remaps.end() ? topic : it->second;
  }

  TopicEntry& entry(const std::string& name, const TypeOps& ops, const Qos& qos, const std::string& who) {
    auto& t = topics[name];
    if (t.ops && t.ops->name != ops.name)
      throw ConfigError("topic " + name, "topic '" + name + "' has type " + t.ops->name + " but " + who + " uses " +
                                             ops.name);
    if (!t.ops) {
      t.name = name;
      t.ops = &ops;
      t.qos = qos;
    }
    return t;
  }

  void deliver_local(TopicEntry& t, const std::shared_ptr<const void>& msg) {
    for (auto& s : t.subs) {
      if (s.slot->failed) continue;
      s.slot->box.post([cb = s.cb, msg] { (*cb)(msg); });
    }
    if (!self->cfg_.sim_clock) return;
    timers_cv.notify_all();
  }

  void publish(TopicEntry& t, std::shared_ptr<const void> msg) {
    deliver_local(t, msg);
    if (bridge && t.dds_writer) bridge->write(t.name, msg.get());
  }

  std::shared_ptr<detail::PublisherBase> make_publisher(Slot* s, const std::string& topic, const TypeOps& ops,
                                                        const Qos& qos);
  void make_subscription(Slot* s, const std::string& topic, const TypeOps& ops, const Qos& qos,
                         detail::ErasedCallback cb);
  void add_timer(Slot* s, double period_s, std::function<void()> cb);

  void run_guarded(Slot& s, const std::function<void()>& fn) {
    if (s.failed) return;
    try {
      fn();
    } catch (const std::exception& e) {
      mark_failed(s, e.what());
    } catch (...) {
      mark_failed(s, "unknown exception");
    }
  }

  void mark_failed(Slot& s, const std::string& what) {
    s.failed = true;
    s.failure = what;
    s.box.clear();
    (s.log ? s.log : log)->error("component failed: {}", what);
    report(s, DiagLevel::Error, "failed: " + what, {});
    if (self->cfg_.on_failure == "stop") request_shutdown("failure: " + s.name);
  }

  void report(const Slot& s, DiagLevel level, const std::string& text,
              const std::vector<std::pair<std::string, double>>& counters) {
    if (!diag_pub) return;
    auto d = std::make_shared<peral::msg::Diagnostics>();
    d->header(make_header(now(), s.name));
    d->component(s.name);
    d->level(static_cast<std::uint8_t>(level));
    d->text(text);
    for (auto& [k, v] : counters) {
      peral::msg::Counter c;
      c.name(k);
      c.value(v);
      d->counters().push_back(std::move(c));
    }
    diag_pub->publish(d);
  }

  // Lockstep: run every mailbox dry, in config order, until nothing is pending.
  void drain() {
    std::function<void()> fn;
    bool any = true;
    while (any) {
      any = false;
      for (auto& s : slots) {
        while (s->box.try_pop(fn)) {
          run_guarded(*s, fn);
          any = true;
        }
      }
      while (external.box.try_pop(fn)) {
        run_guarded(external, fn);
        any = true;
      }
    }
  }

  RunSummary run_lockstep(double duration_s);
  RunSummary run_threads(double duration_s);
};

namespace {

class PublisherImpl : public detail::PublisherBase {
 public:
  PublisherImpl(Host::Impl* h, TopicEntry* t) : h_(h), t_(t) {}
  void publish(std::shared_ptr<const void> msg) override {
    if (!h_->dry_run) h_->publish(*t_, std::move(msg));
  }
  const std::string& topic() const override { return t_->name; }
  std::size_t remote_subscribers() const override { return h_->bridge ? h_->bridge->remote_readers(t_->name) : 0; }

 private:
  Host::Impl* h_;
  TopicEntry* t_;
};

class ContextImpl : public Context {
 public:
  ContextImpl(Host::Impl* h, Slot* s) : h_(h), s_(s) {}
  void timer(double period_s, std::function<void()> cb) override { h_->add_timer(s_, period_s, std::move(cb)); }
  Time now() const override { return h_->now(); }
  bool sim_clock() const override { return h_->self->config().sim_clock; }
  const std::string& name() const override { return s_->name; }
  spdlog::logger& log() override { return *s_->log; }
  std::uint64_t seed() const override { return s_->seed; }
  void report(DiagLevel level, const std::string& text,
              const std::vector<std::pair<std::string, double>>& counters) override {
    h_->report(*s_, level, text, counters);
  }
  void request_shutdown(const std::string& reason) override { h_->request_shutdown("shutdown: " + s_->name + ": " + reason); }
  bool dry_run() const override { return h_->dry_run; }

 protected:
  void declare_param(ParamDecl d) override {
    for (auto& p : s_->params)
      if (p.key == d.key) throw ConfigError(d.key, "param '" + d.key + "' declared twice by the component");
    const YAML::Node& params = s_->cfg.params;
    if (params[d.key]) {
      try {
        d.assign(params[d.key]);
      } catch (const YAML::Exception&) {
        throw ConfigError(d.key, "expected " + d.type + ", got '" + YAML::Dump(params[d.key]) + "'");
      }
      if (!d.choices.empty()) {
        auto v = params[d.key].as<std::string>();
        if (std::find(d.choices.begin(), d.choices.end(), v) == d.choices.end()) {
          std::string all;
          for (auto& c : d.choices) all += (all.empty() ? "" : ", ") + c;
          throw ConfigError(d.key, "'" + v + "' is not valid; valid: " + all);
        }
      }
    } else if (d.required && !h_->dry_run) {
      throw ConfigError(d.key, "missing required value (" + d.doc + ")");
    }
    s_->params.push_back(std::move(d));
  }
  std::shared_ptr<detail::PublisherBase> make_publisher(const std::string& topic, const TypeOps& ops,
                                                        const Qos& qos) override {
    return h_->make_publisher(s_, topic, ops, qos);
  }
  void make_subscription(const std::string& topic, const TypeOps& ops, const Qos& qos,
                         detail::ErasedCallback cb) override {
    h_->make_subscription(s_, topic, ops, qos, std::move(cb));
  }

 private:
  Host::Impl* h_;
  Slot* s_;
};

}  // namespace

std::shared_ptr<detail::PublisherBase> Host::Impl::make_publisher(Slot* s, const std::string& topic_in,
                                                                  const TypeOps& ops, const Qos& qos) {
  std::string topic = resolve(s, topic_in);
  std::lock_guard lk(topics_mu);
  auto& t = entry(topic, ops, qos, s ? s->name : "host");
  t.publishers.push_back(s ? s->name : "host");
  if (bridge && !t.dds_writer) {
    bridge->add_writer(topic, ops, qos);
    t.dds_writer = true;
  }
  return std::make_shared<PublisherImpl>(this, &t);
}

void Host::Impl::make_subscription(Slot* s, const std::string& topic_in, const TypeOps& ops, const Qos& qos,
                                   detail::ErasedCallback cb) {
  std::string topic = resolve(s, topic_in);
  std::lock_guard lk(topics_mu);
  if (started && s != &external) throw std::runtime_error("subscribe after start is not supported (topic " + topic + ")");
  auto& t = entry(topic, ops, qos, s->name);
  t.subs.push_back({s, std::make_shared<const detail::ErasedCallback>(std::move(cb))});
  t.subscribers.push_back(s->name);
  if (bridge && !t.dds_reader) {
    TopicEntry* tp = &t;
    bridge->add_reader(topic, ops, qos, [this, tp](std::shared_ptr<const void> m) { deliver_local(*tp, m); });
    t.dds_reader = true;
  }
}

void Host::Impl::add_timer(Slot* s, double period_s, std::function<void()> cb) {
  if (!(period_s > 0)) throw ConfigError("timer", "timer period must be > 0 s, got " + std::to_string(period_s));
  if (dry_run) return;
  std::lock_guard lk(timers_mu);
  auto t = std::make_unique<Timer>();
  t->period = Time::from_sec(period_s).ns;
  t->next = (started ? now().ns : (self->cfg_.sim_clock ? sim_now.load() : 0)) + t->period;
  t->seq = timer_seq++;
  t->slot = s;
  t->cb = std::move(cb);
  if (started || self->cfg_.sim_clock) due.push(t.get());
  timers.push_back(std::move(t));
  timers_cv.notify_all();
}

RunSummary Host::Impl::run_lockstep(double duration_s) {
  RunSummary r;
  const auto w0 = std::chrono::steady_clock::now();
  const std::int64_t t0 = sim_now.load();
  const std::int64_t end = duration_s > 0 ? t0 + Time::from_sec(duration_s).ns : INT64_MAX;  // <= 0: until shutdown
  const double pace = self->cfg_.pace;
  drain();
  while (!shutdown && g_signals == 0) {
    Timer* t = nullptr;
    {
      std::lock_guard lk(timers_mu);
      if (!due.empty() && due.top()->next <= end) {
        t = due.top();
        due.pop();
      }
    }
    if (!t) break;
    sim_now = t->next;
    if (pace > 0) {
      auto target = w0 + std::chrono::nanoseconds(static_cast<std::int64_t>((t->next - t0) / pace));
      std::this_thread::sleep_until(target);
    }
    t->slot->box.post(t->cb);
    t->next += t->period;
    {
      std::lock_guard lk(timers_mu);
      due.push(t);
    }
    drain();
  }
  if (!shutdown && g_signals == 0 && end != INT64_MAX) sim_now = end;
  r.sim_seconds = Time{sim_now.load() - t0}.sec();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  return r;
}

RunSummary Host::Impl::run_threads(double duration_s) {
  RunSummary r;
  const auto w0 = std::chrono::steady_clock::now();
  for (auto& s : slots) {
    s->box.reopen();
    s->thread = std::thread([this, sp = s.get()] {
      std::function<void()> fn;
      while (sp->box.wait_pop(fn)) run_guarded(*sp, fn);
    });
  }
  external.box.reopen();
  external.thread = std::thread([this] {
    std::function<void()> fn;
    while (external.box.wait_pop(fn)) run_guarded(external, fn);
  });
  const bool forever = duration_s <= 0;
  const auto deadline = w0 + std::chrono::nanoseconds(Time::from_sec(std::max(0.0, duration_s)).ns);
  {
    std::unique_lock lk(timers_mu);
    while (!shutdown && g_signals == 0) {
      auto wake = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
      if (!forever) wake = std::min(wake, deadline);
      if (!due.empty()) {
        auto in = std::chrono::nanoseconds(due.top()->next - wall_ns());
        wake = std::min(wake, std::chrono::steady_clock::now() + in);
      }
      timers_cv.wait_until(lk, wake);
      while (!due.empty() && due.top()->next <= wall_ns()) {
        Timer* t = due.top();
        due.pop();
        t->slot->box.post(t->cb);
        t->next += t->period;
        if (t->next < wall_ns()) t->next = wall_ns() + t->period;  // overrun: skip, don't burst
        due.push(t);
      }
      if (!forever && std::chrono::steady_clock::now() >= deadline) break;
    }
  }
  for (auto& s : slots) s->box.close();
  external.box.close();
  for (auto& s : slots)
    if (s->thread.joinable()) s->thread.join();
  if (external.thread.joinable()) external.thread.join();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  r.sim_seconds = r.wall_seconds;
  return r;
}

Host::Host(HostConfig cfg) : cfg_(std::move(cfg)), impl_(std::make_unique<Impl>()) {
  impl_->self = this;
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

void Host::configure(bool dry_run) {
  impl_->dry_run = dry_run;
  if (!dry_run && cfg_.dds.enabled && !impl_->bridge)
    impl_->bridge = std::make_unique<DdsBridge>(cfg_.domain_id, cfg_.dds, cfg_.name);
  if (!impl_->diag_pub) {
    impl_->diag_pub = impl_->make_publisher(nullptr, "diagnostics", type_ops<peral::msg::Diagnostics>(), Qos::state(50));
    if (cfg_.sim_clock) {
      impl_->clock_pub = impl_->make_publisher(nullptr, "clock", type_ops<peral::msg::Clock>(), Qos::sensor(1));
      Slot* ext = &impl_->external;
      impl_->add_timer(ext, cfg_.clock_period, [this] {
        peral::msg::Clock c;
        c.clock(to_msg(now()));
        impl_->clock_pub->publish(std::make_shared<const peral::msg::Clock>(c));
      });
    }
  }
  for (const auto& c : cfg_.components) add_component(c);
}

void Host::add_component(const ComponentConfig& c) {
  auto where = cfg_.source + ":" + std::to_string(c.line) + ": components." + c.name;
  for (auto& s : impl_->slots)
    if (s->name == c.name) throw ConfigProblem(where + ": duplicate component name '" + c.name + "'");
  const ComponentInfo* info;
  try {
    info = &plugins_->load(c.type);
  } catch (const std::exception& e) {
    throw ConfigProblem(where + ".type: " + e.what());
  }
  auto s = std::make_unique<Slot>();
  s->name = c.name;
  s->type = c.type;
  s->cfg = c;
  s->log = make_logger(c.name);
  s->seed = splitmix(cfg_.seed ^ fnv1a(c.name));
  s->ctx = std::make_unique<ContextImpl>(impl_.get(), s.get());
  s->comp.reset(info->create());
  Slot* sp = s.get();
  impl_->slots.push_back(std::move(s));
  // "FILE:LINE" of a param key; values given with --set have no line.
  auto loc = [&](int line0) { return line0 >= 0 ? cfg_.source + ":" + std::to_string(line0 + 1) : cfg_.source + " (--set)"; };
  auto line_of = [&](const std::string& key) {
    const YAML::Node& p = c.params;
    for (auto it = p.begin(); it != p.end(); ++it)
      if (it->first.as<std::string>() == key) return loc(it->first.Mark().line);
    return loc(c.line - 1);
  };
  try {
    sp->comp->configure(*sp->ctx);
  } catch (const ConfigError& e) {
    impl_->slots.pop_back();
    throw ConfigProblem(line_of(e.key()) + ": components." + c.name + ".params." +
                        e.key() + ": " + e.what());
  } catch (const std::exception& e) {
    impl_->slots.pop_back();
    throw ConfigProblem(where + ": configure failed: " + e.what());
  }
  // Every key given must have been declared.
  std::vector<std::string> declared;
  for (auto& p : sp->params) declared.push_back(p.key);
  for (auto it = c.params.begin(); it != c.params.end(); ++it) {
    auto key = it->first.as<std::string>();
    if (std::find(declared.begin(), declared.end(), key) != declared.end()) continue;
    auto hint = did_you_mean(key, declared);
    std::string all;
    for (auto& d : declared) all += (all.empty() ? "" : ", ") + d;
    impl_->slots.pop_back();
    throw ConfigProblem(loc(it->first.Mark().line) + ": components." + c.name +
                        ".params." + key + ": unknown param of type '" + c.type + "'" +
                        (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; valid: " + (all.empty() ? "none" : all));
  }
}

void Host::start() {
  if (impl_->started) return;
  impl_->configuring = false;
  if (!cfg_.sim_clock) {
    std::lock_guard lk(impl_->timers_mu);
    auto t = wall_ns();
    for (auto& tm : impl_->timers) {
      tm->next = t + tm->period;
      impl_->due.push(tm.get());
    }
  }
  impl_->started = true;
  for (auto& s : impl_->slots) impl_->run_guarded(*s, [&] { s->comp->start(); });
}

RunSummary Host::run_for(double duration_s) {
  if (!impl_->started) start();
  RunSummary r = cfg_.sim_clock ? impl_->run_lockstep(duration_s) : impl_->run_threads(duration_s);
  if (g_signals) r.stop_reason = "signal";
  else if (impl_->shutdown) r.stop_reason = impl_->shutdown_reason;
  else r.stop_reason = "duration";
  for (auto& s : impl_->slots)
    if (s->failed) r.failed.push_back(s->name);
  return r;
}

void Host::spin() {
  if (cfg_.sim_clock) impl_->drain();
}

void Host::stop() {
  if (!impl_ || impl_->stopped || !impl_->started) return;
  impl_->stopped = true;
  if (cfg_.sim_clock) impl_->drain();
  for (auto it = impl_->slots.rbegin(); it != impl_->slots.rend(); ++it) {
    Slot& s = **it;
    try {
      s.comp->stop();
    } catch (const std::exception& e) {
      s.log->error("stop() threw: {}", e.what());
    }
  }
}

Time Host::now() const { return impl_->now(); }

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
  std::vector<TopicInfo> out;
  for (auto& [n, t] : impl_->topics) out.push_back({n, t.ops->name, t.qos.name(), t.publishers, t.subscribers});
  return out;
}

void Host::publish_external(const std::string& topic, const TypeOps& ops, const Qos& qos,
                            std::shared_ptr<const void> msg) {
  TopicEntry* t;
  {
    std::lock_guard lk(impl_->topics_mu);
    t = &impl_->entry(topic, ops, qos, "external");
    if (impl_->bridge && !t->dds_writer) {
      impl_->bridge->add_writer(topic, ops, qos);
      t->dds_writer = true;
    }
  }
  impl_->publish(*t, std::move(msg));
}

void Host::subscribe_external(const std::string& topic, const TypeOps& ops, const Qos& qos, detail::ErasedCallback cb) {
  impl_->make_subscription(&impl_->external, topic, ops, qos, std::move(cb));
}

DdsBridge* Host::dds() { return impl_->bridge.get(); }

void Host::install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool Host::signal_received() { return g_signals > 0; }

}  // namespace peral::host
