// Closed-loop LIO on the analytic room: accuracy, and the fault paths (IMU gap, LiDAR dropout,
// time going backwards, too few points) are counted, reported and recovered from.
#include <gtest/gtest.h>

#include <random>

#include "peral/odometry/lidar_inertial_odometry.hpp"
#include "peral/odometry/so3.hpp"
#include "synthetic_world.hpp"

using namespace peral::odometry;
using namespace peral::odometry::test;

namespace {

struct RunStats {
  double ate_rmse{0}, max_err{0}, max_att_err_deg{0};
  int frames_ok{0};
};

// Feeds IMU at 200 Hz and frames at 10 Hz up to `T`; `skip_frame(k)` drops frame k,
// `skip_imu(t)` drops IMU samples.
RunStats run(
    LidarInertialOdometry& lio, const Trajectory& traj, double T, std::mt19937& rng,
    const std::function<bool(int)>& skip_frame = [](int) { return false; },
    const std::function<bool(double)>& skip_imu = [](double) { return false; },
    double noise = 0.01) {
  SyntheticWorld world;
  RunStats st;
  double se = 0;
  int n = 0;
  std::normal_distribution<double> gn(0, 1);
  const double imu_dt = 0.005, frame_dt = 0.1;
  int next_frame = 0;
  for (int k = 0; k * imu_dt <= T; ++k) {
    const double t = k * imu_dt;
    if (!skip_imu(t)) {
      ImuSample s = imu_at(traj, t);
      s.gyro += Eigen::Vector3d(gn(rng), gn(rng), gn(rng)) * 1e-3 +
                Eigen::Vector3d(0.002, -0.001, 0.0015);
      s.acc += Eigen::Vector3d(gn(rng), gn(rng), gn(rng)) * 1e-2;
      lio.add_imu(s);
    }
    // A frame covering [t0, t0 + 0.1) is processed once IMU reached its end.
    const double t0 = next_frame * frame_dt;
    if (t + 1e-9 >= t0 + frame_dt) {
      if (!skip_frame(next_frame)) {
        FrameOptions fo;
        fo.points = 4000;
        fo.range_noise = noise;
        LidarFrame f = make_frame(world, traj, t0, fo, rng);
        FrameResult r = lio.add_frame(f);
        if (r.status == FrameResult::Status::Ok) {
          ++st.frames_ok;
          const Pose truth = traj(r.state.t);
          const double e = (lio.lidar_pose(r.state).translation() - truth.p).norm();
          se += e * e;
          ++n;
          st.max_err = std::max(st.max_err, e);
          st.max_att_err_deg = std::max(
              st.max_att_err_deg, so3_log(truth.R.transpose() * r.state.R).norm() * 180 / M_PI);
        }
      }
      ++next_frame;
    }
  }
  st.ate_rmse = n ? std::sqrt(se / n) : 1e9;
  return st;
}

LioConfig config_for(const Trajectory& traj) {
  LioConfig c;
  c.initial_lidar_pose.linear() = traj(0).R;
  c.initial_lidar_pose.translation() = traj(0).p;
  return c;
}

}  // namespace

TEST(LioSynthetic, WobblyFigure8StaysWithinThreeCentimetres) {
  const Trajectory traj = wobbly_figure8(1.0);
  LidarInertialOdometry lio(config_for(traj));
  std::mt19937 rng(11);
  const RunStats st = run(lio, traj, 25.0, rng);
  std::printf("synthetic figure-8: ATE %.4f m, max %.4f m, max att %.3f deg, ok frames %d\n",
              st.ate_rmse, st.max_err, st.max_att_err_deg, st.frames_ok);
  EXPECT_GT(st.frames_ok, 230);
  EXPECT_LT(st.ate_rmse, 0.03);
  EXPECT_LT(st.max_att_err_deg, 1.0);
  EXPECT_LT(lio.state().bg.norm(), 0.01);
}

TEST(LioSynthetic, LidarDropoutDegradesThenRecovers) {
  const Trajectory traj = wobbly_figure8(1.0, 0.5, 0.5);
  LioConfig cfg = config_for(traj);
  cfg.max_coast = 0.5;
  LidarInertialOdometry lio(cfg);
  std::mt19937 rng(5);
  bool saw_degraded = false;
  // Frames 50..59 (1 s) are lost: the filter coasts, reports degraded, then re-registers.
  RunStats st = run(lio, traj, 10.0, rng, [&](int k) {
    if (k >= 50 && k < 60) {
      saw_degraded = saw_degraded || lio.degraded();
      return true;
    }
    return false;
  });
  EXPECT_TRUE(saw_degraded);
  EXPECT_FALSE(lio.degraded());
  EXPECT_EQ(lio.counters().degraded_events, 1);
  EXPECT_EQ(lio.counters().recoveries, 1);
  EXPECT_LT(st.ate_rmse, 0.05);
}

TEST(LioSynthetic, ImuGapIsCountedAndSurvived) {
  const Trajectory traj = wobbly_figure8(1.0, 0.5, 0.5);
  LidarInertialOdometry lio(config_for(traj));
  std::mt19937 rng(6);
  RunStats st = run(
      lio, traj, 8.0, rng, [](int) { return false; }, [](double t) { return t > 4.0 && t < 4.12; });
  EXPECT_GE(lio.counters().imu_gaps, 1);
  EXPECT_LT(st.ate_rmse, 0.05);
}

TEST(LioSynthetic, BadFramesAreRejectedWithReasons) {
  const Trajectory traj = wobbly_figure8(1.0, 0.5, 0.5);
  LidarInertialOdometry lio(config_for(traj));
  std::mt19937 rng(8);
  run(lio, traj, 3.0, rng);
  const NavState before = lio.state();
  const long backwards0 = lio.counters().frames_time_backwards;
  // A frame stamped in the past.
  LidarFrame old;
  old.stamp = before.t - 1.0;
  old.points.push_back({{1, 0, 0}, 0.0f, 1.0f});
  EXPECT_EQ(lio.add_frame(old).status, FrameResult::Status::TimeBackwards);
  EXPECT_EQ(lio.counters().frames_time_backwards, backwards0 + 1);
  // A frame with a handful of points: coast on the IMU, do not jump.
  for (int k = 1; k <= 4; ++k) lio.add_imu(imu_at(traj, before.t + 0.005 * k));
  LidarFrame few;
  few.stamp = before.t;
  for (int i = 0; i < 10; ++i)
    few.points.push_back({{2.0f, 0.1f * float(i), 0.5f}, 0.002f * float(i), 1.0f});
  FrameResult r = lio.add_frame(few);
  EXPECT_EQ(r.status, FrameResult::Status::TooFewPoints);
  EXPECT_EQ(lio.counters().frames_too_few, 1);
  EXPECT_LT((r.state.p - before.p).norm(), 0.1);
  // An empty frame and an IMU sample going backwards.
  LidarFrame empty;
  empty.stamp = r.state.t + 0.001;
  EXPECT_NE(lio.add_frame(empty).status, FrameResult::Status::Ok);
  EXPECT_FALSE(lio.add_imu(imu_at(traj, 0.5)).has_value());
  EXPECT_GE(lio.counters().imu_time_backwards, 1);
}
