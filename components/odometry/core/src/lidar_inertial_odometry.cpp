#include "peral/odometry/lidar_inertial_odometry.hpp"

#include <algorithm>
#include <ctime>

#include "peral/odometry/deskew.hpp"
#include "peral/odometry/so3.hpp"

namespace peral::odom {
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
double ms_since(double t0) { return Clock::now() - t0; }
ImuSample mean(const ImuSample& a, const ImuSample& b) {
  return {b.t, 0.5 * (a.gyro + b.gyro), 0.5 * (a.acc + b.acc)};
}

}  // namespace

const char* to_string(FrameResult::Status s) {
  switch (s) {
    case FrameResult::Status::Ok: return "ok";
    case FrameResult::Status::MapInitialised: return "map_initialised";
    case FrameResult::Status::NotInitialised: return "not_initialised";
    case FrameResult::Status::TimeBackwards: return "time_backwards";
    case FrameResult::Status::TooFewPoints: return "too_few_points";
    case FrameResult::Status::NoMatch: return "no_match";
  }
  return "?";
}

LidarInertialOdometry::LidarInertialOdometry(LioConfig cfg)
    : cfg_(cfg), init_(cfg.init), prop_(cfg.noise), map_(cfg.map), p2p_(cfg.plane), down_(cfg.downsample) {}

Eigen::Isometry3d LidarInertialOdometry::lidar_pose(const NavState& x) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = x.R;
  T.translation() = x.p + x.R * cfg_.lidar_in_body;
  return T;
}

bool LidarInertialOdometry::degraded() const {
  return initialised_ && last_imu_t_ - last_update_t_ > cfg_.max_coast;
}

void LidarInertialOdometry::initialise(const ImuInitResult& r, const ImuSample& last) {
  const Eigen::Matrix3d R0 = cfg_.initial_lidar_pose.rotation();
  const double yaw = yaw_of(R0);
  state_ = NavState{};
  state_.t = r.t;
  state_.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r.R_tilt;
  state_.p = cfg_.initial_lidar_pose.translation() - state_.R * cfg_.lidar_in_body;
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
  reset_fast();
}

std::optional<NavState> LidarInertialOdometry::add_imu(const ImuSample& s) {
  if (!s.gyro.allFinite() || !s.acc.allFinite() || s.t <= last_imu_t_) {
    ++cnt_.imu_time_backwards;
    return std::nullopt;
  }
  ++cnt_.imu;
  if (last_imu_t_ > -1e299 && s.t - last_imu_t_ > cfg_.imu_gap) ++cnt_.imu_gaps;
  last_imu_t_ = s.t;
  if (!initialised_) {
    if (auto r = init_.add(s)) initialise(*r, s);
    cnt_.init_restarts = init_.restarts();
    return std::nullopt;
  }
  imu_buf_.push_back(s);
  if (degraded() && !was_degraded_) {
    was_degraded_ = true;
    ++cnt_.degraded_events;
  }
  const ImuSample m = mean(fast_last_, s);
  prop_.step(fast_, nullptr, m.gyro, m.acc, s.t);
  fast_last_ = s;
  return fast_;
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
    } else if (t_end - last_meas_.t > cfg_.imu_gap) {
      ++cnt_.imu_extrapolated;
    }
    prop_.step(state_, &P_, m.gyro, m.acc, t_end, traj);
  }
  if (traj) traj->push_back({state_.t, state_.R, state_.p, state_.v, traj->empty() ? Eigen::Vector3d::Zero() : traj->back().omega,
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

int LidarInertialOdometry::iterated_update(const std::vector<Eigen::Vector3f>& pts, FrameResult& res) {
  const NavState prior = state_;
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
    // Error of the current iterate relative to the prior, in the prior's tangent space.
    Vec18 e;
    e.segment<3>(kP) = x.p - prior.p;
    e.segment<3>(kTh) = so3_log(prior.R.transpose() * x.R);
    e.segment<3>(kV) = x.v - prior.v;
    e.segment<3>(kBg) = x.bg - prior.bg;
    e.segment<3>(kBa) = x.ba - prior.ba;
    e.segment<3>(kG) = x.g - prior.g;
    A = Pinv;
    A.topLeftCorner<6, 6>() += w * sys.HtH;
    Vec18 b = -Pinv * e;
    b.head<6>() -= w * sys.Htz;
    const Vec18 dx = A.ldlt().solve(b);
    x.p += dx.segment<3>(kP);
    x.R = x.R * so3_exp(dx.segment<3>(kTh));
    x.v += dx.segment<3>(kV);
    x.bg += dx.segment<3>(kBg);
    x.ba += dx.segment<3>(kBa);
    x.g += dx.segment<3>(kG);
    if (dx.segment<3>(kP).norm() < cfg_.converged_step && dx.segment<3>(kTh).norm() < cfg_.converged_step) break;
  }
  x.R = Eigen::Quaterniond(x.R).normalized().toRotationMatrix();
  state_ = x;
  P_ = A.ldlt().solve(Cov::Identity());
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return inliers;
}

FrameResult LidarInertialOdometry::add_frame(const LidarFrame& f) {
  const auto t_start = Clock::now();
  FrameResult res;
  ++cnt_.frames;
  res.points_in = static_cast<int>(f.points.size());
  if (!initialised_) {
    ++cnt_.frames_before_init;
    return res;
  }
  // 1. Frame end = newest point time; reject frames that do not move time forward.
  float t_max = 0;
  for (const auto& p : f.points) t_max = std::max(t_max, p.t);
  const double t_end = f.stamp + t_max;
  if (t_end <= state_.t) {
    ++cnt_.frames_time_backwards;
    res.status = FrameResult::Status::TimeBackwards;
    res.state = state_;
    res.P = P_;
    return res;
  }
  // 2. Forward propagation to the frame end, keeping the trajectory for deskew.
  traj_.clear();
  propagate_to(t_end, &traj_);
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
    res.status = res.inliers >= cfg_.min_inliers ? FrameResult::Status::Ok : FrameResult::Status::NoMatch;
    if (res.status == FrameResult::Status::NoMatch) ++cnt_.frames_no_match;
  }
  const bool good = res.status == FrameResult::Status::Ok || res.status == FrameResult::Status::MapInitialised;
  if (good) {
    // 6. Grow the map with the registered points, keep it bounded around the robot.
    t0 = Clock::now();
    const Eigen::Matrix3f R = state_.R.cast<float>();
    const Eigen::Vector3f p = state_.p.cast<float>();
    for (auto& q : sub_) q = R * q + p;
    map_.insert(sub_);
    if (++frames_since_prune_ >= 10) {
      map_.prune(state_.p);
      frames_since_prune_ = 0;
    }
    res.registered.resize(body_.size());
    for (std::size_t i = 0; i < body_.size(); ++i) res.registered[i] = R * body_[i] + p;
    res.ms_update = ms_since(t0);
    last_update_t_ = state_.t;
    ++cnt_.frames_ok;
    if (was_degraded_) {
      was_degraded_ = false;
      ++cnt_.recoveries;
    }
  }
  reset_fast();
  res.state = state_;
  res.P = P_;
  res.ms_total = ms_since(t_start);
  return res;
}

}  // namespace peral::odom
