#pragma once
// Range: the valid values of a numeric param, declared with it (Context::param) so that the host
// checks every configured value in one place, for `peral run` and `peral check` alike, and
// `peral components describe` shows the bounds. For a list param it bounds every element.
#include <limits>
#include <string>

namespace peral {

struct Range {
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  bool lo_open{false};  ///< lo itself excluded
  bool hi_open{false};  ///< hi itself excluded

  /// [lo, hi]
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (0, hi]: periods, rates, sizes that must not be zero
  static Range positive(double hi = std::numeric_limits<double>::infinity()) {
    return {0.0, hi, true, false};
  }
  /// [lo, inf)
  static Range at_least(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), false, false};
  }

  /// NaN is never inside.
  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "(0, 10000]", "[1, inf)"
  std::string text() const;
  /// "must be in (0, 10000] Hz, got 1e+12"
  std::string violation(double v, const std::string& unit) const;
};

}  // namespace peral
