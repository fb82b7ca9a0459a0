#pragma once
// Classifies the stamps of a sensor stream against the clock the samples arrive on: regular,
// a gap (time passed on both clocks: an outage), a jump (the stamps moved, the receive clock
// did not), or a single outlier (one stamp off, the next ones back on the old timeline).
// A discontinuity is only confirmed as a jump once `confirm` samples agree on the new timeline,
// so one bad stamp never moves the timeline (it is dropped and counted).
#include <cmath>

namespace peral::odometry {

struct StampMonitorConfig {
  double gap{0.05};    ///< [s] interval counted as a gap
  double outage{0.2};  ///< [s] gap beyond which the stream counts as interrupted
  double jump{0.25};   ///< [s] |d stamp - d arrival| beyond this is a clock jump
  int confirm{3};      ///< samples on a new timeline before a jump is accepted
};

class StampMonitor {
 public:
  enum class Verdict {
    Accept,  ///< on the current timeline
    Gap,     ///< accepted, after an interval > outage (interval in gap())
    Held,    ///< dropped: off the current timeline, not (yet) confirmed as a jump
    Jump,    ///< accepted as the first sample of a new timeline (size in jump())
  };
  explicit StampMonitor(StampMonitorConfig cfg = {}) : cfg_(cfg) {}
  /// `arrival` [s] on the receive clock, NaN when unknown (then only the stamps are judged:
  /// forward discontinuities count as gaps, backward ones as jumps).
  Verdict check(double stamp, double arrival = NAN);
  double last() const { return last_; }  ///< newest accepted stamp
  double last_arrival() const { return last_arr_; }
  double gap() const { return gap_; }            ///< [s] interval of the last Gap
  double jump() const { return jump_; }          ///< [s] stamp jump of the last Jump
  double period() const { return period_; }      ///< [s] smoothed sample interval
  long outliers() const { return outliers_; }    ///< held samples never confirmed
  long backwards() const { return backwards_; }  ///< held samples stamped before last()
  bool started() const { return started_; }
  void reset() { *this = StampMonitor(cfg_); }

 private:
  bool continues(double t0, double a0, double t, double a) const;
  StampMonitorConfig cfg_;
  bool started_{false};
  double last_{0}, last_arr_{NAN}, gap_{0}, jump_{0}, period_{0};
  int cand_n_{0};
  double cand_t_{0}, cand_arr_{NAN};
  long outliers_{0}, backwards_{0};
};

}  // namespace peral::odometry
