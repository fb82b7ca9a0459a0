#include "peral/odometry/imu_propagator.hpp"

#include "peral/odometry/so3.hpp"

namespace peral::odometry {

void ImuPropagator::step(NavState& x, Cov* P, const Eigen::Vector3d& gyro,
                         const Eigen::Vector3d& acc, double t_to,
                         std::vector<TrajSample>* traj) const {
  const double dt = t_to - x.t;
  if (dt <= 0) return;
  const Eigen::Vector3d w = gyro - x.bg;
  const Eigen::Vector3d a = acc - x.ba;
  const Eigen::Matrix3d dR = so3_exp(w * dt);
  const Eigen::Matrix3d R_mid = x.R * so3_exp(w * (0.5 * dt));
  const Eigen::Vector3d acc_w = R_mid * a + x.g;
  if (traj) traj->push_back({x.t, x.R, x.p, x.v, w, acc_w});

  if (P) {
    // Error-state transition (right-perturbed attitude), first order in dt.
    Cov F = Cov::Identity();
    F.block<3, 3>(kP, kV) = Eigen::Matrix3d::Identity() * dt;
    F.block<3, 3>(kTh, kTh) = dR.transpose();
    F.block<3, 3>(kTh, kBg) = -Eigen::Matrix3d::Identity() * dt;
    F.block<3, 3>(kV, kTh) = -R_mid * skew(a) * dt;
    F.block<3, 3>(kV, kBa) = -R_mid * dt;
    F.block<3, 3>(kV, kG) = Eigen::Matrix3d::Identity() * dt;
    Cov Q = Cov::Zero();
    const auto sq = [](double s) { return s * s; };
    Q.block<3, 3>(kTh, kTh).diagonal().setConstant(sq(noise_.gyro_noise) * dt);
    Q.block<3, 3>(kV, kV).diagonal().setConstant(sq(noise_.acc_noise) * dt);
    Q.block<3, 3>(kBg, kBg).diagonal().setConstant(sq(noise_.gyro_bias_walk) * dt);
    Q.block<3, 3>(kBa, kBa).diagonal().setConstant(sq(noise_.acc_bias_walk) * dt);
    *P = F * (*P) * F.transpose() + Q;
  }

  x.p += x.v * dt + 0.5 * acc_w * dt * dt;
  x.v += acc_w * dt;
  x.R = x.R * dR;
  x.t = t_to;
}

}  // namespace peral::odometry
