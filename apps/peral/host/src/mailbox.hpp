#pragma once
// A component's executor queue: jobs posted from any thread, run one at a time, in post order.
// Bounded per queue key: a subscription's deliveries (or a timer's calls) carry the key and the
// subscription's depth, so at most `depth` of them wait at once; one more drops the oldest
// waiting one (keep-last), whatever the consumer's speed. Jobs without a key (start, stop,
// host calls) are not bounded.
#include <algorithm>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <unordered_map>

namespace peral::host {

struct CallbackStats;

/// One callback to run, with what the profiler needs (null stats: not profiled).
struct Job {
  std::function<void()> fn;
  CallbackStats* stats{nullptr};
  std::int64_t posted_ns{0};  ///< steady clock at post, when profiled
  const void* queue{
      nullptr};  ///< bounded queue this job counts against (a subscription, a timer); null: none
  std::size_t depth{0};  ///< at most this many jobs of `queue` wait (0: unbounded)
};

class Mailbox {
 public:
  /// Queue `job` (nothing when closed). True when it displaced the oldest waiting job of its
  /// queue: that job is dropped unrun, and with it the message it held.
  bool post(Job job) {
    Job displaced;  // destroyed after unlocking: it may hold the last reference to a large message
    bool dropped = false;
    {
      std::lock_guard lk(mu_);
      if (closed_) return false;
      if (job.queue) {
        std::size_t& n = waiting_[job.queue];
        if (job.depth > 0 && n >= job.depth) {
          auto it = std::find_if(q_.begin(), q_.end(),
                                 [&](const Job& j) { return j.queue == job.queue; });
          displaced = std::move(*it);
          q_.erase(it);
          --n;
          dropped = true;
        }
        ++n;
      }
      q_.push_back(std::move(job));
      if (q_.size() > peak_) peak_ = q_.size();
    }
    cv_.notify_one();
    return dropped;
  }
  bool try_pop(Job& out) {
    std::lock_guard lk(mu_);
    if (q_.empty()) return false;
    take(out);
    return true;
  }
  /// Blocks until a job arrives or the mailbox is closed (then false).
  bool wait_pop(Job& out) {
    std::unique_lock lk(mu_);
    cv_.wait(lk, [&] { return closed_ || !q_.empty(); });
    if (q_.empty()) return false;
    take(out);
    return true;
  }
  void close() {
    {
      std::lock_guard lk(mu_);
      closed_ = true;
      q_.clear();
      waiting_.clear();
    }
    cv_.notify_all();
  }
  void reopen() {
    std::lock_guard lk(mu_);
    closed_ = false;
  }
  void clear() {
    std::lock_guard lk(mu_);
    q_.clear();
    waiting_.clear();
  }
  std::size_t size() const {
    std::lock_guard lk(mu_);
    return q_.size();
  }
  /// Most jobs ever waiting at once.
  std::size_t peak() const {
    std::lock_guard lk(mu_);
    return peak_;
  }

 private:
  void take(Job& out) {
    out = std::move(q_.front());
    q_.pop_front();
    if (!out.queue) return;
    auto it = waiting_.find(out.queue);
    if (it != waiting_.end() && --it->second == 0) waiting_.erase(it);
  }

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Job> q_;
  std::unordered_map<const void*, std::size_t> waiting_;  ///< jobs waiting per bounded queue
  std::size_t peak_{0};
  bool closed_{false};
};

}  // namespace peral::host
