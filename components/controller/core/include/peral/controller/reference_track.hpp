#pragma once
// Time-parametrised reference x*(t) from planner samples, linearly interpolated.
#include <string>
#include <vector>

#include "peral/controller/types.hpp"

namespace peral::controller {

class ReferenceTrack {
 public:
  /// Validates (finite fields, strictly increasing t, at least 2 samples); on failure keeps the
  /// previous track and fills `why`.
  bool load(std::vector<RefSample> samples, std::string* why = nullptr);
  bool empty() const { return s_.empty(); }
  double duration() const { return s_.empty() ? 0.0 : s_.back().t; }
  /// Sample at `t`; before the start / after the end: first / last pose with zero speed.
  RefSample at(double t) const;
  /// Path curvature at `t` [1/m] (w / v where moving, else 0).
  double curvature(double t) const;

 private:
  std::vector<RefSample> s_;
};

}  // namespace peral::controller
