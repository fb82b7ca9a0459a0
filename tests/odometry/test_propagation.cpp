// IMU propagation against closed-form motion; IMU initialisation from a stationary interval.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <functional>

#include "peral/odometry/imu_initializer.hpp"
#include "peral/odometry/imu_propagator.hpp"
#include "peral/odometry/so3.hpp"

using namespace peral::odometry;

namespace {
void run(ImuPropagator& prop, NavState& x, Cov& P, const std::function<ImuSample(double)>& imu,
         double T) {
  const double dt = 1.0 / 200;
  ImuSample last = imu(x.t);
  const int n = static_cast<int>(std::lround(T / dt));
  const double t0 = x.t;
  for (int k = 1; k <= n; ++k) {
    ImuSample s = imu(t0 + k * dt);
    prop.step(x, &P, 0.5 * (last.gyro + s.gyro), 0.5 * (last.acc + s.acc), s.t);
    last = s;
  }
}
}  // namespace

TEST(ImuPropagation, ConstantAccelerationMatchesClosedForm) {
  ImuPropagator prop;
  NavState x;
  x.R = rpy_to_rot(0.1, -0.2, 0.7);  // tilted body: gravity must be removed through R
  x.v = {0.1, 0.0, -0.05};
  Cov P = Cov::Identity() * 1e-6;
  const Eigen::Vector3d a_w(0.5, -0.2, 0.1);
  const Eigen::Matrix3d R0 = x.R;
  run(
      prop, x, P,
      [&](double t) {
        return ImuSample{t, Eigen::Vector3d::Zero(), R0.transpose() * (a_w - x.g)};
      },
      2.0);
  const Eigen::Vector3d p_true = Eigen::Vector3d(0.1, 0, -0.05) * 2.0 + 0.5 * a_w * 4.0;
  EXPECT_LT((x.p - p_true).norm(), 1e-9);
  EXPECT_LT((x.v - (Eigen::Vector3d(0.1, 0, -0.05) + a_w * 2.0)).norm(), 1e-9);
  EXPECT_LT(so3_log(R0.transpose() * x.R).norm(), 1e-12);
  EXPECT_NEAR(x.t, 2.0, 1e-12);
}

TEST(ImuPropagation, ConstantRateTurnMatchesCircle) {
  ImuPropagator prop;
  NavState x;
  const double w = 0.8, v = 0.5, r = v / w;  // circle of radius v/w, heading +x at start
  x.v = {v, 0, 0};
  Cov P = Cov::Identity() * 1e-6;
  // Body frame: constant yaw rate, centripetal accel +y, specific force +z against gravity.
  auto imu = [&](double t) { return ImuSample{t, {0, 0, w}, {0, v * w, 9.81}}; };
  const double T = 5.0;
  run(prop, x, P, imu, T);
  const Eigen::Vector3d p_true(r * std::sin(w * T), r * (1 - std::cos(w * T)), 0);
  EXPECT_LT((x.p - p_true).norm(), 1e-4) << x.p.transpose() << " vs " << p_true.transpose();
  EXPECT_NEAR(yaw_of(x.R), std::remainder(w * T, 2 * M_PI), 1e-9);
  EXPECT_NEAR(x.v.norm(), v, 1e-4);
  // Uncertainty only grows without measurements, and stays symmetric positive definite.
  EXPECT_GT(P(0, 0), 1e-6);
  EXPECT_LT((P - P.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Cov>(P).eigenvalues().minCoeff(), 0.0);
}

TEST(ImuPropagation, BiasIsRemoved) {
  ImuPropagator prop;
  NavState x;
  x.bg = {0.01, -0.02, 0.005};
  x.ba = {0.05, 0.02, -0.03};
  Cov P = Cov::Identity() * 1e-6;
  run(
      prop, x, P,
      [&](double t) {
        return ImuSample{t, x.bg, x.ba + Eigen::Vector3d(0, 0, 9.81)};
      },
      3.0);
  EXPECT_LT(x.p.norm(), 1e-9);
  EXPECT_LT(so3_log(x.R).norm(), 1e-12);
}

TEST(ImuInitializer, RecoversTiltAndGyroBias) {
  ImuInitializer init({0.5, 0.02, 0.15, 9.81});
  const Eigen::Matrix3d R = rpy_to_rot(0.05, -0.12, 0.0);
  const Eigen::Vector3d bg(0.003, -0.002, 0.001);
  std::optional<ImuInitResult> r;
  for (int k = 0; k < 200 && !r; ++k)
    r = init.add({k * 0.005, bg, R.transpose() * Eigen::Vector3d(0, 0, 9.81)});
  ASSERT_TRUE(r.has_value());
  EXPECT_LT(so3_log(r->R_tilt.transpose() * R).norm(), 1e-9);
  EXPECT_LT((r->bg - bg).norm(), 1e-12);
}

TEST(ImuInitializer, WaitsWhileMoving) {
  ImuInitializer init({0.5, 0.02, 0.15, 9.81});
  std::optional<ImuInitResult> r;
  for (int k = 0; k < 400 && !r; ++k)
    r = init.add({k * 0.005, {0, 0, 0.3 * std::sin(k * 0.1)}, {0, 0, 9.81}});
  EXPECT_FALSE(r.has_value());
  EXPECT_GT(init.restarts(), 0);
}
