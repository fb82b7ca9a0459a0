#include "peral/sim/command_link.hpp"

namespace peral::sim {

void CommandLink::send(double t, double left, double right) {
  WheelSetPoint sp{left, right};
  if (cfg_.float32) sp = {static_cast<float>(left), static_cast<float>(right)};
  queue_.push_back({t + cfg_.latency, sp});
  // A link never holds more than a few commands in flight; bound it so a stalled consumer
  // (no receive calls) cannot grow it.
  if (queue_.size() > 4096) queue_.pop_front();
}

bool CommandLink::receive(double t, WheelSetPoint& out) {
  bool got = false;
  while (!queue_.empty() && queue_.front().arrive <= t + 1e-12) {
    out = queue_.front().sp;
    queue_.pop_front();
    got = true;
  }
  return got;
}

}  // namespace peral::sim
