// Deskew: a frame recorded by a spinning, moving sensor comes out undistorted in the
// frame-end body frame.
#include <gtest/gtest.h>

#include <random>

#include "peral/odometry/deskew.hpp"
#include "peral/odometry/so3.hpp"
#include "synthetic_world.hpp"

using namespace peral::odometry;
using namespace peral::odometry::test;

TEST(Deskew, SpinningSensorFrameIsUndistorted) {
  SyntheticWorld world;
  const double rate = 3.0;  // [rad/s] yaw spin, plus forward motion and a pitch rate
  Trajectory traj = [&](double t) {
    return Pose{rpy_to_rot(0.0, 0.2 * t, rate * t), Eigen::Vector3d(0.8 * t, 0.1 * t * t, 1.0)};
  };
  std::mt19937 rng(7);
  const double t0 = 0.3, T = 0.1;
  LidarFrame f = make_frame(world, traj, t0, {3000, T, 0.0, 0.1, 40}, rng);
  ASSERT_GT(f.points.size(), 2500u);

  // Propagate the true start state through exact 200 Hz IMU samples.
  ImuPropagator prop;
  NavState x;
  x.t = t0;
  x.R = traj(t0).R;
  x.p = traj(t0).p;
  x.v = (traj(t0 + 1e-4).p - traj(t0 - 1e-4).p) / 2e-4;
  std::vector<TrajSample> samples;
  ImuSample last = imu_at(traj, t0);
  for (double t = t0 + 0.005; t < t0 + T + 1e-9; t += 0.005) {
    ImuSample s = imu_at(traj, t);
    prop.step(x, nullptr, 0.5 * (last.gyro + s.gyro), 0.5 * (last.acc + s.acc), s.t, &samples);
    last = s;
  }
  samples.push_back({x.t, x.R, x.p, x.v, samples.back().omega, samples.back().acc_w});
  std::vector<Eigen::Vector3f> out;
  deskew(f, samples, x, Eigen::Isometry3d::Identity(), out);

  const Pose end = traj(x.t);
  double max_err = 0, max_raw = 0;
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const Pose P = traj(t0 + f.points[i].t);
    const Eigen::Vector3d world_pt = P.R * f.points[i].p.cast<double>() + P.p;
    const Eigen::Vector3d truth = end.R.transpose() * (world_pt - end.p);
    max_err = std::max(max_err, (out[i].cast<double>() - truth).norm());
    max_raw = std::max(max_raw, (f.points[i].p.cast<double>() - truth).norm());
  }
  EXPECT_GT(max_raw, 0.3) << "the frame should be visibly distorted";
  EXPECT_LT(max_err, 2e-3) << "deskewed points off by " << max_err << " m";
}
