#include "profiler.hpp"

#include <algorithm>
#include <ctime>
#include <map>

namespace peral::host {
namespace {

Percentiles percentiles(const LatencyHistogram& h) {
  return {static_cast<double>(h.percentile(0.50)) * 1e-3,
          static_cast<double>(h.percentile(0.90)) * 1e-3,
          static_cast<double>(h.percentile(0.99)) * 1e-3, static_cast<double>(h.max()) * 1e-3};
}

}  // namespace

CallbackStats* Profiler::add(const std::string& component, const std::string& callback) {
  std::lock_guard lk(mu_);
  int same = 0;
  for (auto& s : stats_)
    if (s.component == component &&
        (s.callback == callback || s.callback.rfind(callback + " #", 0) == 0))
      ++same;
  auto& s = stats_.emplace_back();
  s.component = component;
  s.callback = same ? callback + " #" + std::to_string(same + 1) : callback;
  return &s;
}

void Profiler::begin() {
  wall0_ = steady_ns();
  cpu0_ = process_cpu_ns();
}

std::int64_t Profiler::thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t Profiler::process_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

ProfileReport Profiler::report(const std::vector<ComponentName>& components,
                               std::vector<TopicProfile> topics) const {
  std::lock_guard lk(mu_);
  ProfileReport r;
  r.wall_s = static_cast<double>(steady_ns() - wall0_) * 1e-9;
  r.process_cpu_s = static_cast<double>(process_cpu_ns() - cpu0_) * 1e-9;
  std::map<std::string, ComponentProfile> by_name;
  for (const auto& c : components) by_name[c.name] = {c.name, c.type, 0, 0.0};
  for (const auto& s : stats_) {
    CallbackProfile c;
    c.component = s.component;
    c.callback = s.callback;
    c.calls = s.calls;
    c.cpu_s = static_cast<double>(s.cpu_ns) * 1e-9;
    c.wall_s = static_cast<double>(s.wall_ns) * 1e-9;
    c.run = percentiles(s.run);
    c.delay = percentiles(s.delay);
    auto [it, fresh] =
        by_name.try_emplace(s.component, ComponentProfile{s.component, std::string("-"), 0, 0.0});
    auto& comp = it->second;
    comp.calls += s.calls;
    comp.cpu_s += c.cpu_s;
    r.callbacks_cpu_s += c.cpu_s;
    r.callbacks.push_back(std::move(c));
  }
  for (auto& [n, c] : by_name) r.components.push_back(c);
  auto by_cpu = [](const auto& a, const auto& b) { return a.cpu_s > b.cpu_s; };
  std::stable_sort(r.components.begin(), r.components.end(), by_cpu);
  std::stable_sort(r.callbacks.begin(), r.callbacks.end(), by_cpu);
  std::sort(topics.begin(), topics.end(),
            [](const auto& a, const auto& b) { return a.topic < b.topic; });
  r.topics = std::move(topics);
  return r;
}

}  // namespace peral::host
