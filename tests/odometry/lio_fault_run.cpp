#include "lio_fault_run.hpp"

#include <Eigen/Eigenvalues>
#include <random>

#include "peral/odometry/so3.hpp"

namespace peral::odometry::test {

double FaultRun::max_valid_err(double t_from) const {
  double m = 0;
  for (const auto& f : frames)
    if (f.t >= t_from && pose_valid(f.health)) m = std::max(m, f.pos_err);
  return m;
}

double FaultRun::max_valid_att_deg(double t_from) const {
  double m = 0;
  for (const auto& f : frames)
    if (f.t >= t_from && pose_valid(f.health)) m = std::max(m, f.att_err_deg);
  return m;
}

bool FaultRun::saw(Health h) const {
  for (const auto& f : frames)
    if (f.health == h) return true;
  return false;
}

LioConfig config_for(const Trajectory& traj, const FaultPlan& plan) {
  LioConfig c;
  c.initial_lidar_pose.linear() = traj(0).R;
  c.initial_lidar_pose.translation() = traj(0).p;
  c.lidar_in_body = plan.imu_in_lidar.inverse();
  c.imu_time_offset = plan.imu_clock_lag;
  return c;
}

FaultRun run_faults(LidarInertialOdometry& lio, const SyntheticWorld& world, const Trajectory& traj,
                    double T, const FaultPlan& plan, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gn(0, 1);
  // The IMU's own trajectory: rigidly attached at imu_in_lidar.
  const Trajectory imu_traj = [&](double t) {
    const Pose L = traj(t);
    return Pose{L.R * plan.imu_in_lidar.linear(), L.p + L.R * plan.imu_in_lidar.translation()};
  };
  FaultRun run;
  const double imu_dt = 0.005, frame_dt = 0.1;
  int next_frame = 0;
  for (int k = 0; k * imu_dt <= T + 1e-9; ++k) {
    const double t = k * imu_dt;
    if (!plan.drop_imu(t)) {
      ImuSample s = imu_at(imu_traj, t);
      s.gyro += Eigen::Vector3d(gn(rng), gn(rng), gn(rng)) * 1e-3 +
                Eigen::Vector3d(0.002, -0.001, 0.0015);
      s.acc += Eigen::Vector3d(gn(rng), gn(rng), gn(rng)) * 1e-2;
      s.t = plan.clock(t) - plan.imu_clock_lag;
      if (plan.outlier_at >= 0 && std::abs(t - plan.outlier_at) < 0.5 * imu_dt)
        s.t += plan.outlier_shift;
      lio.add_imu(s, t);
    }
    lio.tick(t);
    // A frame covering [t0, t0 + 0.1) is handed over once the IMU should have reached its end.
    const double t0 = next_frame * frame_dt;
    if (t + 1e-9 >= t0 + frame_dt + imu_dt) {
      FrameOptions fo;
      fo.points = plan.points;
      fo.range_noise = plan.range_noise;
      LidarFrame f = make_frame(world, traj, t0, fo, rng);
      f.stamp = plan.clock(t0);
      const FrameResult r = lio.add_frame(f, t);
      ++next_frame;
      if (r.status == FrameResult::Status::NotInitialised) continue;
      float t_max = 0;
      for (const auto& p : f.points) t_max = std::max(t_max, p.t);
      FrameTrace tr;
      tr.t = t0 + t_max;
      tr.health = r.health;
      tr.status = r.status;
      tr.weak = r.weak_directions;
      // Truth at the state's time (the state may lag the frame when it was rejected).
      const double t_true = tr.t + (r.state.t - (f.stamp + t_max));
      const Pose truth = traj(t_true);
      const Eigen::Isometry3d L = lio.lidar_pose(r.state);
      tr.pos_err = (L.translation() - truth.p).norm();
      tr.att_err_deg = so3_log(truth.R.transpose() * L.rotation()).norm() * 180 / M_PI;
      tr.sigma_p = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(r.P.block<3, 3>(kP, kP))
                                 .eigenvalues()
                                 .maxCoeff());
      run.frames.push_back(tr);
    }
  }
  return run;
}

}  // namespace peral::odometry::test
