#include "peral/metrics/false_targets.hpp"

namespace peral::metrics {

void FalseTargetCounter::add(const std::vector<TargetObservation>& targets) {
  ++messages_;
  for (const auto& t : targets) {
    if (!t.confirmed) continue;
    bool near_truth = false;
    for (const auto& g : truths_)
      near_truth = near_truth || (t.position.head<2>() - g.head<2>()).norm() <= radius_;
    if (!near_truth) false_ids_.insert(t.id);
  }
}

}  // namespace peral::metrics
