#pragma once
// Odometry accuracy: absolute trajectory error (position RMSE) against ground truth, and
// relative drift (final position error over travelled distance).
#include "peral/metrics/pose_sample.hpp"

namespace peral::metrics {

enum class AteAlign {
  None,  ///< frames already coincide (odometry starts at the sim's start pose)
  Se3,   ///< best rigid alignment first (Horn/Umeyama without scale)
};

struct AteResult {
  double rmse{0.0};         ///< [m]
  double mean{0.0};         ///< [m]
  double max{0.0};          ///< [m]
  double final_error{0.0};  ///< [m] at the last matched estimate
  double path_length{0.0};  ///< [m] travelled by the truth over the matched span
  double drift_pct{0.0};    ///< final_error / path_length * 100, 0 if no motion
  std::size_t matched{0};   ///< estimates with a truth sample around them
  bool valid() const { return matched > 0; }
};

/// Match each estimate to the truth interpolated at its time, then compare positions.
AteResult compute_ate(const Trajectory& estimate, const Trajectory& truth,
                      AteAlign align = AteAlign::None);

}  // namespace peral::metrics
