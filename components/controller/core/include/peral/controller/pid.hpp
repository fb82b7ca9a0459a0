#pragma once
// PID with a clamped integrator, integral separation (anti-windup) and a filtered derivative.

namespace peral::controller {

struct PidGains {
  double kp{0.0};
  double ki{0.0};
  double kd{0.0};
  double i_limit{1.0};  ///< bound on |ki * integral| (output units)
  double d_tau{0.03};   ///< derivative low-pass time constant [s]
  double i_band{1e9};   ///< integrate only while |e| <= i_band (integral separation)
};

class Pid {
 public:
  explicit Pid(PidGains g = {}) : g_(g) {}
  /// One step with error `e` over `dt` [s]; non-finite e or dt returns 0 and keeps the state.
  double step(double e, double dt);
  void reset();

 private:
  PidGains g_;
  double integral_{0.0};
  double prev_e_{0.0};
  double d_filt_{0.0};
  bool has_prev_{false};
};

}  // namespace peral::controller
