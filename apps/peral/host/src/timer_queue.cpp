#include "timer_queue.hpp"

#include <algorithm>

#include "profiler.hpp"

namespace peral::host {

// Depth 1: a call still waiting when the next is due is replaced (an overrunning component
// skips periods instead of growing a backlog).
Job make_job(const Timer& t) {
  return Job{t.cb, t.stats, t.stats ? Profiler::steady_ns() : 0, &t, 1};
}

void TimerQueue::add(Slot* slot, std::int64_t period_ns, std::function<void()> cb,
                     const std::int64_t* first_due, CallbackStats* stats) {
  {
    std::lock_guard lk(mu_);
    auto t = std::make_unique<Timer>();
    t->period = period_ns;
    t->seq = seq_++;
    t->slot = slot;
    t->cb = std::move(cb);
    t->stats = stats;
    if (first_due) {
      t->next = *first_due;
      due_.push(t.get());
    }
    timers_.push_back(std::move(t));
  }
  cv_.notify_all();
}

void TimerQueue::arm_all(std::int64_t from_ns) {
  std::lock_guard lk(mu_);
  for (auto& t : timers_) {
    t->next = from_ns + t->period;
    due_.push(t.get());
  }
}

Timer* TimerQueue::pop_due(std::int64_t limit_ns) {
  std::lock_guard lk(mu_);
  if (due_.empty() || due_.top()->next > limit_ns) return nullptr;
  Timer* t = due_.top();
  due_.pop();
  return t;
}

void TimerQueue::rearm(Timer* t) {
  std::lock_guard lk(mu_);
  t->next += t->period;
  due_.push(t);
}

void TimerQueue::wait(std::chrono::steady_clock::time_point limit, std::int64_t now_ns) {
  std::unique_lock lk(mu_);
  auto wake_at = limit;
  if (!due_.empty())
    wake_at = std::min(wake_at, std::chrono::steady_clock::now() +
                                    std::chrono::nanoseconds(due_.top()->next - now_ns));
  cv_.wait_until(lk, wake_at);
}

void TimerQueue::fire_due(std::int64_t now_ns, const std::function<void(Timer&)>& fire) {
  std::lock_guard lk(mu_);
  while (!due_.empty() && due_.top()->next <= now_ns) {
    Timer* t = due_.top();
    due_.pop();
    fire(*t);
    t->next += t->period;
    if (t->next < now_ns) t->next = now_ns + t->period;  // overrun: skip, don't burst
    due_.push(t);
  }
}

std::size_t TimerQueue::size() const {
  std::lock_guard lk(mu_);
  return timers_.size();
}

}  // namespace peral::host
