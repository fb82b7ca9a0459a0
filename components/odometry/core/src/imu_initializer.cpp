#include "peral/odometry/imu_initializer.hpp"

#include <cmath>

namespace peral::odometry {

std::optional<ImuInitResult> ImuInitializer::add(const ImuSample& s) {
  window_.push_back(s);
  if (window_.back().t - window_.front().t < cfg_.duration) return std::nullopt;
  Eigen::Vector3d mg = Eigen::Vector3d::Zero(), ma = Eigen::Vector3d::Zero();
  for (const auto& m : window_) mg += m.gyro, ma += m.acc;
  const double n = static_cast<double>(window_.size());
  mg /= n, ma /= n;
  double vg = 0, va = 0;
  for (const auto& m : window_) vg += (m.gyro - mg).squaredNorm(), va += (m.acc - ma).squaredNorm();
  if (std::sqrt(vg / n) > cfg_.max_gyro_std || std::sqrt(va / n) > cfg_.max_acc_std ||
      ma.norm() < 1.0) {
    // Moving: keep waiting, start a fresh window from this sample.
    ++restarts_;
    window_.assign(1, s);
    return std::nullopt;
  }
  ImuInitResult r;
  // At rest the accelerometer reads -g in body: find the tilt that maps it onto +z.
  const Eigen::Vector3d up_body = ma.normalized();
  Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(up_body, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Remove the yaw FromTwoVectors may introduce so the caller's yaw is the heading.
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  R = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  r.R_tilt = R;
  r.bg = mg;
  r.ba = up_body * (ma.norm() - cfg_.gravity);
  r.t = s.t;
  return r;
}

}  // namespace peral::odometry
