#include "peral/odometry/stamp_monitor.hpp"

namespace peral::odometry {

bool StampMonitor::continues(double t0, double a0, double t, double a) const {
  const double d = t - t0;
  if (!(d > 0)) return false;
  if (std::isnan(a) || std::isnan(a0)) return true;  // stamps alone: any forward step continues
  return std::abs(d - (a - a0)) < cfg_.jump;
}

StampMonitor::Verdict StampMonitor::check(double t, double arrival) {
  if (!started_) {
    started_ = true, last_ = t, last_arr_ = arrival;
    return Verdict::Accept;
  }
  if (continues(last_, last_arr_, t, arrival)) {
    // Back on (or still on) the current timeline: a pending candidate was a single outlier.
    if (cand_n_ > 0) outliers_ += cand_n_, cand_n_ = 0;
    const double d = t - last_;
    if (d < cfg_.gap) period_ = period_ > 0 ? 0.95 * period_ + 0.05 * d : d;
    last_ = t, last_arr_ = arrival;
    if (d > cfg_.outage) {
      gap_ = d;
      return Verdict::Gap;
    }
    return Verdict::Accept;
  }
  if (t <= last_) ++backwards_;
  // Off the timeline: start or extend a candidate timeline.
  if (cand_n_ > 0 && continues(cand_t_, cand_arr_, t, arrival) && t - cand_t_ < cfg_.outage) {
    ++cand_n_;
  } else {
    if (cand_n_ > 0) outliers_ += cand_n_;
    cand_n_ = 1;
  }
  cand_t_ = t, cand_arr_ = arrival;
  if (cand_n_ < cfg_.confirm) return Verdict::Held;
  // Confirmed: the jump is the stamp change not explained by the receive clock.
  const double da = std::isnan(arrival) || std::isnan(last_arr_) ? 0.0 : arrival - last_arr_;
  jump_ = t - last_ - da;
  cand_n_ = 0;
  last_ = t, last_arr_ = arrival;
  return Verdict::Jump;
}

}  // namespace peral::odometry
