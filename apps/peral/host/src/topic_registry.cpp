#include "topic_registry.hpp"

#include "profiler.hpp"
#include "slot.hpp"

namespace peral::host {

TopicEntry& TopicRegistry::entry(const std::string& name, const TypeOps& ops, const Qos& qos,
                                 const std::string& who) {
  auto& t = topics_[name];
  if (t.ops && t.ops->name != ops.name)
    throw ConfigError("topic " + name, "topic '" + name + "' has type " + t.ops->name + " but " +
                                           who + " uses " + ops.name);
  if (!t.ops) {
    t.name = name;
    t.ops = &ops;
    t.qos = qos;
  }
  return t;
}

void TopicEntry::add_subscriber(Subscriber s) {
  std::lock_guard lk(subs_mu_);
  auto next = std::make_shared<std::vector<Subscriber>>(*subs_);
  next->push_back(std::move(s));
  subs_ = std::move(next);
}

std::shared_ptr<const std::vector<Subscriber>> TopicEntry::subscribers_now() const {
  std::lock_guard lk(subs_mu_);
  return subs_;
}

void TopicRegistry::deliver(TopicEntry& t, const std::shared_ptr<const void>& msg) {
  t.published.fetch_add(1, std::memory_order_relaxed);
  const auto subs = t.subscribers_now();
  for (const auto& s : *subs) {
    if (s.slot->failed) continue;
    Job job{[cb = s.cb, msg, tp = &t] {
              tp->delivered.fetch_add(1, std::memory_order_relaxed);
              (*cb)(msg);
            },
            s.stats, s.stats ? Profiler::steady_ns() : 0, s.cb.get(), s.depth};
    if (s.slot->box.post(std::move(job))) t.dropped.fetch_add(1, std::memory_order_relaxed);
  }
}

std::vector<Host::TopicInfo> TopicRegistry::info() const {
  std::lock_guard lk(mu_);
  std::vector<Host::TopicInfo> out;
  for (auto& [n, t] : topics_)
    out.push_back({n, t.ops->name, t.qos.name(), t.publishers, t.subscribers});
  return out;
}

std::vector<TopicRegistry::Drops> TopicRegistry::drops() const {
  std::lock_guard lk(mu_);
  std::vector<Drops> out;
  for (auto& [n, t] : topics_) out.push_back({n, t.qos.kind, t.dropped.load()});
  return out;
}

std::vector<TopicProfile> TopicRegistry::counters() const {
  std::lock_guard lk(mu_);
  std::vector<TopicProfile> out;
  for (auto& [n, t] : topics_)
    out.push_back({n, t.published.load(), t.delivered.load(), t.dropped.load()});
  return out;
}

}  // namespace peral::host
