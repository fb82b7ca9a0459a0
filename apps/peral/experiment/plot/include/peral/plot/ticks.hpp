#pragma once
// "Nice" axis ticks (1, 2, 5 x 10^k steps) and their labels.
#include <string>
#include <vector>

namespace peral::plot {

struct Ticks {
  std::vector<double> values;
  double step{1.0};
  double lo{0.0}, hi{1.0};  ///< axis range, widened to whole steps
};

/// About `target` ticks covering [lo, hi]; a degenerate range is widened around its value.
Ticks nice_ticks(double lo, double hi, int target = 6);
/// Label with as many decimals as the step needs ("0.25", "10", "-1.5").
std::string tick_label(double v, double step);

}  // namespace peral::plot
