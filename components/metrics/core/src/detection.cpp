#include "peral/metrics/detection.hpp"

namespace peral::metrics {

void DetectionTracker::add(double t, const std::vector<TargetObservation>& targets) {
  // The message is the detector's current belief: the closest counted target is "the" detection.
  double best = -1.0;
  std::size_t far = 0;
  for (const auto& tg : targets) {
    if (cfg_.require_confirmed && !tg.confirmed) continue;
    const double d = (tg.position.head<2>() - cfg_.truth.head<2>()).norm();
    if (d <= cfg_.radius) {
      if (best < 0.0 || d < best) best = d;
    } else {
      ++far;
    }
  }
  result_.false_positives = far;
  if (best < 0.0) return;
  if (!result_.detected) {
    result_.detected = true;
    result_.time_to_detect_s = t;
  }
  result_.error_m = best;
}

}  // namespace peral::metrics
