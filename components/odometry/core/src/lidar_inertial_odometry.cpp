#include "peral/odometry/lidar_inertial_odometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "peral/odometry/deskew.hpp"
#include "peral/odometry/so3.hpp"

namespace peral::odometry {
namespace {

// Stage costs are CPU time of the calling thread: what the frame costs, independent of how
// busy the machine is (wall-clock latency would include time spent preempted).
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
  }
};
double ms_since(double t0) {
  return Clock::now() - t0;
}
ImuSample mean(const ImuSample& a, const ImuSample& b) {
  return {b.t, 0.5 * (a.gyro + b.gyro), 0.5 * (a.acc + b.acc)};
}
// Unit error-state directions a weak pose direction leaves unobserved: a translation u (world)
// leaves p and v along u and the accelerometer bias along R^T u; a rotation axis a (body)
// leaves the attitude and the gyro bias about a.
int weak_state_directions(const DegeneracyResult& deg, const Eigen::Matrix3d& R,
                          std::array<Vec18, 12>& out) {
  int n = 0;
  for (int i = 0; i < deg.weak && n + 3 <= 12; ++i) {
    const Vec6 d = deg.directions.col(i);
    auto put = [&](int block, const Eigen::Vector3d& axis) {
      out[static_cast<std::size_t>(n)].setZero();
      out[static_cast<std::size_t>(n++)].segment<3>(block) = axis;
    };
    if (d.head<3>().squaredNorm() >= d.tail<3>().squaredNorm()) {
      const Eigen::Vector3d u = d.head<3>().normalized();
      put(kP, u), put(kV, u), put(kBa, R.transpose() * u);
    } else {
      const Eigen::Vector3d a = d.tail<3>().normalized();
      put(kTh, a), put(kBg, a);
    }
  }
  return n;
}

template <typename... A>
std::string fmt(const char* f, A... a) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a...);
  return buf;
}

}  // namespace

const char* to_string(FrameResult::Status s) {
  switch (s) {
    case FrameResult::Status::Ok:
      return "ok";
    case FrameResult::Status::MapInitialised:
      return "map_initialised";
    case FrameResult::Status::NotInitialised:
      return "not_initialised";
    case FrameResult::Status::TimeBackwards:
      return "time_backwards";
    case FrameResult::Status::TooFewPoints:
      return "too_few_points";
    case FrameResult::Status::NoMatch:
      return "no_match";
    case FrameResult::Status::ClockMismatch:
      return "clock_mismatch";
  }
  return "?";
}

const char* to_string(Health h) {
  switch (h) {
    case Health::Initialising:
      return "initialising";
    case Health::Ok:
      return "ok";
    case Health::Degenerate:
      return "degenerate";
    case Health::Coasting:
      return "coasting";
    case Health::Reinitialising:
      return "reinitialising";
    case Health::ImuOutage:
      return "imu_outage";
    case Health::ClockJump:
      return "clock_jump";
    case Health::Diverged:
      return "diverged";
  }
  return "?";
}

LidarInertialOdometry::LidarInertialOdometry(LioConfig cfg)
    : cfg_(cfg),
      init_(cfg.init),
      prop_(cfg.noise),
      map_(cfg.map),
      p2p_(cfg.plane),
      down_(cfg.downsample),
      degeneracy_(cfg.degeneracy),
      imu_clock_(cfg.imu_stamps) {}

Eigen::Isometry3d LidarInertialOdometry::lidar_pose(const NavState& x) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = x.R;
  T.translation() = x.p;
  return T * cfg_.lidar_in_body;
}

Health LidarInertialOdometry::health() const {
  return health_;
}

std::string LidarInertialOdometry::reason() const {
  return reason_;
}

void LidarInertialOdometry::set_health(Health h, std::string why) {
  const bool was_valid = pose_valid(health_) || health_ == Health::Initialising;
  if (was_valid && !pose_valid(h) && h != Health::Initialising) {
    ++cnt_.degraded_events;
    was_degraded_ = true;
  }
  if (was_degraded_ && pose_valid(h)) {
    ++cnt_.recoveries;
    was_degraded_ = false;
  }
  health_ = h;
  reason_ = std::move(why);
}

// Keep the map and the last pose; forget what the interruption made unknown (velocity, the
// IMU's recent history) by widening the prior, then require `reinit_frames` registrations.
void LidarInertialOdometry::start_reinit(const std::string& why) {
  ++cnt_.reinits;
  const auto sq = [](double x) { return x * x; };
  P_.block<3, 3>(kP, kP).diagonal().array() += sq(cfg_.reinit_position_std);
  P_.block<3, 3>(kTh, kTh).diagonal().array() += sq(cfg_.reinit_attitude_std);
  P_.block<3, 3>(kV, kV).diagonal().array() += sq(cfg_.reinit_velocity_std);
  reinit_left_ = cfg_.reinit_frames;
  last_update_t_ = state_.t;
  reason_ = why;
}

bool LidarInertialOdometry::diverged(const NavState& x, const Cov& P) const {
  return !x.p.allFinite() || !x.R.allFinite() || !x.v.allFinite() || !P.allFinite() ||
         x.v.norm() > cfg_.max_speed;
}

void LidarInertialOdometry::initialise(const ImuInitResult& r, const ImuSample& last) {
  // Tilt from gravity (IMU frame), heading such that the LiDAR's yaw is the configured one:
  // yaw(Rz(psi) M) = psi + yaw(M) for the LiDAR attitude M = R_tilt R_bl.
  const Eigen::Matrix3d R_bl = cfg_.lidar_in_body.linear();
  const double psi = yaw_of(cfg_.initial_lidar_pose.rotation()) - yaw_of(r.R_tilt * R_bl);
  state_ = NavState{};
  state_.t = r.t;
  state_.R = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r.R_tilt;
  state_.p = cfg_.initial_lidar_pose.translation() - state_.R * cfg_.lidar_in_body.translation();
  state_.bg = r.bg;
  state_.ba = r.ba;
  state_.g = Eigen::Vector3d(0, 0, -cfg_.init.gravity);
  P_.setZero();
  P_.block<3, 3>(kP, kP).diagonal().setConstant(1e-6);
  P_.block<3, 3>(kTh, kTh).diagonal().setConstant(1e-6);
  P_.block<3, 3>(kV, kV).diagonal().setConstant(1e-4);
  P_.block<3, 3>(kBg, kBg).diagonal().setConstant(1e-6);
  P_.block<3, 3>(kBa, kBa).diagonal().setConstant(1e-3);
  P_.block<3, 3>(kG, kG).diagonal().setConstant(1e-6);
  last_meas_ = last;
  last_update_t_ = r.t;
  imu_buf_.clear();
  initialised_ = true;
  set_health(Health::Ok, "");
  reset_fast();
}

std::optional<NavState> LidarInertialOdometry::add_imu(const ImuSample& in, double arrival) {
  ImuSample s = in;
  s.t += cfg_.imu_time_offset;
  if (!s.gyro.allFinite() || !s.acc.allFinite() || !std::isfinite(s.t)) {
    ++cnt_.imu_invalid;
    return std::nullopt;
  }
  const double prev = imu_clock_.last();
  const bool had = imu_clock_.started();
  const StampMonitor::Verdict v = imu_clock_.check(s.t, arrival);
  cnt_.imu_outliers = imu_clock_.outliers();
  cnt_.imu_time_backwards = imu_clock_.backwards();
  if (v == StampMonitor::Verdict::Held) return std::nullopt;
  ++cnt_.imu;
  if (had && v != StampMonitor::Verdict::Jump && s.t - prev > cfg_.imu_stamps.gap) ++cnt_.imu_gaps;
  if (!initialised_) {
    if (v == StampMonitor::Verdict::Jump || v == StampMonitor::Verdict::Gap)
      init_ = ImuInitializer(cfg_.init);
    if (auto r = init_.add(s)) initialise(*r, s);
    cnt_.init_restarts = init_.restarts();
    return std::nullopt;
  }
  if (v == StampMonitor::Verdict::Jump) {
    // New timeline: re-anchor the filter at this sample, keep pose and map, report it.
    ++cnt_.clock_jumps;
    state_.t = s.t;
    last_meas_ = s;
    imu_buf_.clear();
    start_reinit("");
    set_health(Health::ClockJump,
               fmt("clock jump: IMU stamps moved %+.3f s against the receive clock at t=%.3f; "
                   "re-initialising against the kept map",
                   imu_clock_.jump(), s.t));
    reset_fast();
    return std::nullopt;
  }
  if (v == StampMonitor::Verdict::Gap) {
    // The IMU is back after an outage (frames meanwhile tracked LiDAR-only up to state_.t).
    if (health_ != Health::ImuOutage) ++cnt_.imu_outages;
    if (s.t > state_.t) {
      propagate_lidar_only(s.t, nullptr);
    }
    imu_buf_.clear();
    last_meas_ = s;
    start_reinit("");
    set_health(Health::Reinitialising,
               fmt("re-initialising after a %.2f s IMU outage (map kept, velocity prior widened)",
                   imu_clock_.gap()));
    reset_fast();
    return fast_;
  }
  if (s.t > state_.t) imu_buf_.push_back(s);
  if (pose_valid(health_) && s.t - last_update_t_ > cfg_.max_coast)
    set_health(Health::Coasting,
               fmt("no LiDAR update for %.2f s (IMU only), pose not valid", s.t - last_update_t_));
  const ImuSample m = mean(fast_last_, s);
  prop_.step(fast_, nullptr, m.gyro, m.acc, s.t);
  fast_last_ = s;
  return fast_;
}

void LidarInertialOdometry::tick(double now) {
  if (!initialised_ || std::isnan(now) || std::isnan(imu_clock_.last_arrival())) return;
  const double silent = now - imu_clock_.last_arrival();
  if (silent > cfg_.imu_stamps.outage && health_ != Health::ImuOutage) {
    ++cnt_.imu_outages;
    set_health(Health::ImuOutage,
               fmt("IMU outage: no sample for %.2f s; tracking LiDAR-only, map frozen", silent));
  }
}

void LidarInertialOdometry::propagate_lidar_only(double t_end, std::vector<TrajSample>* traj) {
  // Without IMU: body rate from the last two registered poses, zero world acceleration, and a
  // process noise from what the platform can do (outage_acc_std, outage_rate_std).
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  if (has_prev_good_ && good_.t - prev_good_.t > 1e-3)
    w = so3_log(prev_good_.R.transpose() * good_.R) / (good_.t - prev_good_.t);
  const double T = t_end - state_.t;
  if (T <= 0) return;
  const int n = std::max(1, static_cast<int>(std::ceil(T / 0.005)));
  const double t0 = state_.t;
  for (int k = 1; k <= n; ++k) {
    const double t = k == n ? t_end : t0 + T * k / n;
    const double dt = t - state_.t;
    const Eigen::Matrix3d R_mid = state_.R * so3_exp(w * (0.5 * dt));
    prop_.step(state_, &P_, w + state_.bg, state_.ba - R_mid.transpose() * state_.g, t, traj);
  }
  const auto sq = [](double x) { return x * x; };
  P_.block<3, 3>(kV, kV).diagonal().array() += sq(cfg_.outage_acc_std) * T;
  P_.block<3, 3>(kP, kP).diagonal().array() += sq(0.5 * cfg_.outage_acc_std * T * T);
  P_.block<3, 3>(kTh, kTh).diagonal().array() += sq(cfg_.outage_rate_std * T);
  if (traj)
    traj->push_back({state_.t, state_.R, state_.p, state_.v, traj->empty() ? w : traj->back().omega,
                     Eigen::Vector3d::Zero()});
  last_meas_.t = state_.t;
  last_meas_.gyro = w + state_.bg;
  last_meas_.acc = state_.ba - state_.R.transpose() * state_.g;
}

void LidarInertialOdometry::propagate_to(double t_end, std::vector<TrajSample>* traj) {
  while (!imu_buf_.empty() && imu_buf_.front().t <= t_end) {
    const ImuSample m = mean(last_meas_, imu_buf_.front());
    prop_.step(state_, &P_, m.gyro, m.acc, imu_buf_.front().t, traj);
    last_meas_ = imu_buf_.front();
    imu_buf_.pop_front();
  }
  if (state_.t < t_end) {
    // Frame ends between IMU samples (use the bracketing pair) or after the newest one (hold it).
    ImuSample m = last_meas_;
    if (!imu_buf_.empty()) {
      m = mean(last_meas_, imu_buf_.front());
    } else if (t_end - last_meas_.t > cfg_.imu_stamps.gap) {
      ++cnt_.imu_extrapolated;
    }
    prop_.step(state_, &P_, m.gyro, m.acc, t_end, traj);
  }
  if (traj)
    traj->push_back({state_.t, state_.R, state_.p, state_.v,
                     traj->empty() ? Eigen::Vector3d::Zero() : traj->back().omega,
                     traj->empty() ? Eigen::Vector3d::Zero() : traj->back().acc_w});
}

void LidarInertialOdometry::reset_fast() {
  fast_ = state_;
  fast_last_ = last_meas_;
  for (const auto& s : imu_buf_) {
    const ImuSample m = mean(fast_last_, s);
    prop_.step(fast_, nullptr, m.gyro, m.acc, s.t);
    fast_last_ = s;
  }
}

int LidarInertialOdometry::iterated_update(const std::vector<Eigen::Vector3f>& pts,
                                           FrameResult& res) {
  const NavState prior = state_;
  const Cov prior_P = P_;
  std::array<Vec18, 12> weak;
  int nweak = 0;
  Eigen::LDLT<Cov> ldlt(P_);
  const Cov Pinv = ldlt.solve(Cov::Identity());
  const double w = 1.0 / (cfg_.point_noise * cfg_.point_noise);
  NavState x = prior;
  Cov A = Pinv;
  int inliers = 0, searches = 0;
  NavState searched_at = x;
  for (int it = 0; it < cfg_.max_iterations; ++it) {
    res.iterations = it + 1;
    // Search neighbours on the first `plane_searches` iterations, but only while the pose moved
    // noticeably since the last search; otherwise refine on the planes already found.
    const bool moved = (x.p - searched_at.p).norm() > cfg_.research_step ||
                       so3_log(searched_at.R.transpose() * x.R).norm() * 10.0 > cfg_.research_step;
    const bool search = it == 0 || (searches < cfg_.plane_searches && moved);
    if (search) ++searches, searched_at = x;
    const auto t0 = Clock::now();
    const PlaneSystem sys = p2p_.build(map_, pts, x.R, x.p, &planes_, !search);
    res.ms_search += ms_since(t0);
    inliers = sys.inliers;
    if (inliers < cfg_.min_inliers) return inliers;
    // Degeneracy: eigen-analysis of the LiDAR information; weak directions are projected out
    // of the update (H' = K^T H K, g' = K^T g), so there the prior - the IMU - decides alone
    // and the posterior covariance keeps growing as the IMU's does.
    const DegeneracyResult deg =
        degeneracy_.analyse(sys.HtH, sys.inliers, sys.sum_range2 / sys.inliers);
    Mat6 H = w * sys.HtH;
    Vec6 g = w * sys.Htz;
    if (deg.weak > 0) {
      H = deg.keep.transpose() * H * deg.keep;
      g = deg.keep.transpose() * g;
    }
    res.weak_directions = deg.weak;
    res.info_eigenvalues = deg.eigenvalues;
    if (deg.weak > 0) degenerate_why_ = deg.describe();
    // Error of the current iterate relative to the prior, in the prior's tangent space.
    Vec18 e;
    e.segment<3>(kP) = x.p - prior.p;
    e.segment<3>(kTh) = so3_log(prior.R.transpose() * x.R);
    e.segment<3>(kV) = x.v - prior.v;
    e.segment<3>(kBg) = x.bg - prior.bg;
    e.segment<3>(kBa) = x.ba - prior.ba;
    e.segment<3>(kG) = x.g - prior.g;
    A = Pinv;
    A.topLeftCorner<6, 6>() += H;
    Vec18 b = -Pinv * e;
    b.head<6>() -= g;
    Vec18 dx = A.ldlt().solve(b);
    // Along a weak direction the LiDAR says nothing about the velocity or the biases that
    // drive it either: keep their correction (which would only come through correlations with
    // the constrained directions, i.e. from systematic plane errors) out of those axes.
    nweak = weak_state_directions(deg, x.R, weak);
    for (int i = 0; i < nweak; ++i) {
      const Vec18& d = weak[static_cast<std::size_t>(i)];
      if (d.segment<3>(kV).squaredNorm() + d.segment<3>(kBa).squaredNorm() +
              d.segment<3>(kBg).squaredNorm() >
          0)
        dx -= d * d.dot(dx);
    }
    x.p += dx.segment<3>(kP);
    x.R = x.R * so3_exp(dx.segment<3>(kTh));
    x.v += dx.segment<3>(kV);
    x.bg += dx.segment<3>(kBg);
    x.ba += dx.segment<3>(kBa);
    x.g += dx.segment<3>(kG);
    if (dx.segment<3>(kP).norm() < cfg_.converged_step &&
        dx.segment<3>(kTh).norm() < cfg_.converged_step)
      break;
  }
  x.R = Eigen::Quaterniond(x.R).normalized().toRotationMatrix();
  const double dt = std::max(0.0, x.t - last_update_t_);
  state_ = x;
  P_ = A.ldlt().solve(Cov::Identity());
  // Honest covariance along the weak directions: no smaller than before the update (nothing
  // was measured there), plus the acceleration / rate error an IMU cannot tell from tilt and
  // bias instability, which the filter's white-noise model does not carry.
  for (int i = 0; i < nweak; ++i) {
    const Vec18& d = weak[static_cast<std::size_t>(i)];
    const double deficit = d.dot(prior_P * d) - d.dot(P_ * d);
    if (deficit > 0) P_ += deficit * d * d.transpose();
    const auto sq = [](double v) { return v * v; };
    if (d.segment<3>(kV).squaredNorm() > 0.5)
      P_ += sq(cfg_.degenerate_acc_std) * dt * d * d.transpose();
    if (d.segment<3>(kTh).squaredNorm() > 0.5)
      P_ += sq(cfg_.degenerate_rate_std) * dt * d * d.transpose();
  }
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return inliers;
}

FrameResult LidarInertialOdometry::add_frame(const LidarFrame& f, double arrival) {
  const auto t_start = Clock::now();
  FrameResult res;
  ++cnt_.frames;
  res.points_in = static_cast<int>(f.points.size());
  res.health = health_;
  if (!initialised_) {
    ++cnt_.frames_before_init;
    return res;
  }
  res.state = state_;
  res.P = P_;
  // 1. Frame end = newest point time. Reject frames that do not move time forward, and frames
  //    on another clock than the IMU (both judged against the receive clock).
  float t_max = 0;
  for (const auto& p : f.points) t_max = std::max(t_max, p.t);
  const double t_end = f.stamp + t_max;
  if (t_end <= state_.t) {
    ++cnt_.frames_time_backwards;
    res.status = FrameResult::Status::TimeBackwards;
    return res;
  }
  if (!std::isnan(arrival) && !std::isnan(imu_clock_.last_arrival())) {
    const double skew = (t_end - arrival) - (imu_clock_.last() - imu_clock_.last_arrival());
    if (std::abs(skew) > cfg_.frame_clock_tolerance) {
      ++cnt_.frames_clock_mismatch;
      res.status = FrameResult::Status::ClockMismatch;
      return res;
    }
  }
  // 2. Forward propagation to the frame end, keeping the trajectory for deskew; LiDAR-only
  //    (constant rate, zero acceleration, widened covariance) when the IMU is out.
  const bool imu_out = t_end - imu_clock_.last() > cfg_.imu_stamps.outage;
  if (imu_out && health_ != Health::ImuOutage) {
    ++cnt_.imu_outages;
    set_health(
        Health::ImuOutage,
        fmt("IMU outage: frame at %.3f s, newest IMU %.3f s; tracking LiDAR-only, map frozen",
            t_end, imu_clock_.last()));
  }
  traj_.clear();
  if (imu_out) {
    ++cnt_.frames_lidar_only;
    propagate_lidar_only(t_end, &traj_);
  } else {
    propagate_to(t_end, &traj_);
  }
  // 3. Backward propagation: every point into the body frame at the frame end.
  auto t0 = Clock::now();
  deskew(f, traj_, state_, cfg_.lidar_in_body, body_);
  res.ms_deskew = ms_since(t0);
  // 4. Downsample what the update uses.
  t0 = Clock::now();
  down_.apply(body_, keep_);
  sub_.resize(keep_.size());
  for (std::size_t i = 0; i < keep_.size(); ++i) sub_[i] = body_[keep_[i]];
  res.points_used = static_cast<int>(sub_.size());
  res.ms_downsample = ms_since(t0);

  if (res.points_used < cfg_.min_points) {
    ++cnt_.frames_too_few;
    res.status = FrameResult::Status::TooFewPoints;
  } else if (map_.num_points() == 0) {
    res.status = FrameResult::Status::MapInitialised;
  } else {
    // 5. Iterated update against the map.
    res.inliers = iterated_update(sub_, res);
    res.status =
        res.inliers >= cfg_.min_inliers ? FrameResult::Status::Ok : FrameResult::Status::NoMatch;
    if (res.status == FrameResult::Status::NoMatch) ++cnt_.frames_no_match;
  }
  // 6. Divergence: a non-finite or impossible state goes back to the last good pose.
  if (diverged(state_, P_)) {
    ++cnt_.divergences;
    const double t = state_.t;
    const double speed = state_.v.norm();
    state_ = has_good_ ? good_ : state_;
    state_.t = t;
    state_.v.setZero();
    if (!P_.allFinite()) P_ = Cov::Identity() * 1e-2;
    start_reinit("");
    set_health(Health::Diverged,
               fmt("diverged (speed %.1f m/s or non-finite state): reset to the last good pose, "
                   "re-initialising",
                   speed));
    res.status = FrameResult::Status::NoMatch;
  }
  const bool good =
      res.status == FrameResult::Status::Ok || res.status == FrameResult::Status::MapInitialised;
  if (good) {
    // 7. Grow the map with the registered points (not while tracking without IMU, nor in the
    //    first half of a re-initialisation), keep it bounded around the robot.
    t0 = Clock::now();
    const Eigen::Matrix3f R = state_.R.cast<float>();
    const Eigen::Vector3f p = state_.p.cast<float>();
    const bool frozen =
        imu_out || health_ == Health::ClockJump || health_ == Health::Diverged ||
        (health_ == Health::Reinitialising && reinit_left_ > cfg_.reinit_frames / 2);
    if (!frozen) {
      for (auto& q : sub_) q = R * q + p;
      map_.insert(sub_);
      if (++frames_since_prune_ >= 10) {
        map_.prune(state_.p);
        frames_since_prune_ = 0;
      }
    }
    res.registered.swap(spare_registered_);  // empty when nothing was recycled
    res.registered.resize(body_.size());
    for (std::size_t i = 0; i < body_.size(); ++i) res.registered[i] = R * body_[i] + p;
    res.ms_update = ms_since(t0);
    last_update_t_ = state_.t;
    ++cnt_.frames_ok;
    prev_good_ = good_, has_prev_good_ = has_good_;
    good_ = state_, has_good_ = true;
    // 8. Health after a registered frame.
    if (res.weak_directions > 0) ++cnt_.frames_degenerate;
    if (health_ == Health::ClockJump || health_ == Health::Diverged) {
      if (!imu_out)
        set_health(Health::Reinitialising,
                   std::string("re-initialising after ") + to_string(health_) + ": " + reason_);
    } else if (health_ == Health::Reinitialising) {
      if (--reinit_left_ <= 0) set_health(Health::Ok, "");
    } else if (!imu_out) {
      if (res.weak_directions > 0)
        set_health(Health::Degenerate, "degenerate geometry, IMU carries: " + degenerate_why_);
      else
        set_health(Health::Ok, "");
    }
  }
  cnt_.points_refused = static_cast<long>(down_.refused() + map_.refused_points());
  reset_fast();
  res.health = health_;
  res.state = state_;
  res.P = P_;
  res.ms_total = ms_since(t_start);
  return res;
}

}  // namespace peral::odometry
