#pragma once
// A component's executor queue: callbacks posted from any thread, run one at a time.
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>

namespace peral::host {

class Mailbox {
 public:
  void post(std::function<void()> fn) {
    {
      std::lock_guard lk(mu_);
      if (closed_) return;
      q_.push_back(std::move(fn));
    }
    cv_.notify_one();
  }
  bool try_pop(std::function<void()>& out) {
    std::lock_guard lk(mu_);
    if (q_.empty()) return false;
    out = std::move(q_.front());
    q_.pop_front();
    return true;
  }
  /// Blocks until a callback arrives or the mailbox is closed (then false).
  bool wait_pop(std::function<void()>& out) {
    std::unique_lock lk(mu_);
    cv_.wait(lk, [&] { return closed_ || !q_.empty(); });
    if (q_.empty()) return false;
    out = std::move(q_.front());
    q_.pop_front();
    return true;
  }
  void close() {
    {
      std::lock_guard lk(mu_);
      closed_ = true;
      q_.clear();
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
  }
  std::size_t size() const {
    std::lock_guard lk(mu_);
    return q_.size();
  }

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> q_;
  bool closed_{false};
};

}  // namespace peral::host
