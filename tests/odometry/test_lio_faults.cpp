// Faults the odometry must detect, report and recover from (issue 19), each asserting the health
// state the filter reports and the error bound it holds: degenerate geometry, IMU outages, clock
// jumps and an outlier stamp, LiDAR-IMU extrinsics (rotation, lever arm, time offset).
#include <gtest/gtest.h>

#include <cstdio>

#include "lio_fault_run.hpp"
#include "peral/odometry/so3.hpp"

using namespace peral::odometry;
using namespace peral::odometry::test;

namespace {

void print(const char* name, const FaultRun& r, double t_from = 0) {
  int valid = 0, weak = 0;
  for (const auto& f : r.frames) valid += pose_valid(f.health), weak += f.weak > 0;
  std::printf(
      "%s: %zu frames, %d valid, %d degenerate, max valid err %.3f m / %.2f deg (from t=%.1f), "
      "final %.3f m "
      "(sigma %.3f m), final health %s\n",
      name, r.frames.size(), valid, weak, r.max_valid_err(t_from), r.max_valid_att_deg(t_from),
      t_from, r.final_err(), r.frames.empty() ? 0 : r.frames.back().sigma_p,
      to_string(r.final_health()));
}

FaultRun room_run(const FaultPlan& plan, double T, LioConfig* cfg_out = nullptr,
                  LidarInertialOdometry** keep = nullptr) {
  static std::unique_ptr<LidarInertialOdometry> lio;
  const Trajectory traj = wobbly_figure8(1.0, 0.6, 0.6);
  LioConfig cfg = config_for(traj, plan);
  if (cfg_out) cfg = *cfg_out, cfg.initial_lidar_pose = config_for(traj, plan).initial_lidar_pose;
  lio = std::make_unique<LidarInertialOdometry>(cfg);
  if (keep) *keep = lio.get();
  return run_faults(*lio, SyntheticWorld(), traj, T, plan, 17);
}

}  // namespace

// --- 1. Degenerate geometry ----------------------------------------------------------------

TEST(LioFaults, FeaturelessCorridorIsReportedDegenerateAndBounded) {
  // From x = -10 to +10: the end walls (70-90 m away) stay beyond the 40 m range.
  const Trajectory traj = straight_run(-10, 0.5);
  LidarInertialOdometry lio(config_for(traj));
  const FaultRun r = run_faults(lio, SyntheticWorld::corridor(), traj, 40.0, {}, 21);
  print("corridor 2x160 m, 40 s at 0.5 m/s", r);
  EXPECT_EQ(r.final_health(), Health::Degenerate) << lio.reason();
  EXPECT_NE(lio.reason().find("translation"), std::string::npos) << lio.reason();
  EXPECT_GT(lio.counters().frames_degenerate, 300);
  // The IMU carries the corridor axis: double-integrated, so metres after 40 s (before: 42-73 m
  // reported as ok with sigma ~1 cm); the covariance says so (error within 3 sigma).
  EXPECT_LT(r.final_err(), 6.0);
  EXPECT_GT(r.frames.back().sigma_p, r.final_err() / 3);
}

TEST(LioFaults, StandingStillInFeaturelessCorridor) {
  const Trajectory traj = straight_run(0, 0.0);
  LidarInertialOdometry lio(config_for(traj));
  const FaultRun r = run_faults(lio, SyntheticWorld::corridor(), traj, 40.0, {}, 22);
  print("corridor, standing still 40 s", r);
  EXPECT_EQ(r.final_health(), Health::Degenerate);
  EXPECT_LT(r.final_err(), 5.0);  // before: 21 m, reported ok
  EXPECT_GT(r.frames.back().sigma_p, r.final_err() / 3);
}

TEST(LioFaults, FloorAndCeilingOnlyIsReportedDegenerate) {
  const Trajectory traj = straight_run(0, 0.5);
  LidarInertialOdometry lio(config_for(traj));
  const FaultRun r = run_faults(lio, SyntheticWorld::floor_ceiling(), traj, 40.0, {}, 23);
  print("floor + ceiling only, 40 s at 0.5 m/s", r);
  EXPECT_EQ(r.final_health(), Health::Degenerate);
  EXPECT_GE(r.frames.back().weak, 3) << lio.reason();  // x, y, yaw
  EXPECT_LT(r.final_err(), 3.0);
  EXPECT_GT(r.frames.back().sigma_p, r.final_err() / 3);
}

TEST(LioFaults, BoxRoomIsNotDegenerate) {
  const FaultRun r = room_run({}, 15.0);
  print("box room", r);
  int weak = 0;
  for (const auto& f : r.frames) weak += f.weak > 0;
  EXPECT_EQ(weak, 0);
  EXPECT_EQ(r.final_health(), Health::Ok);
  EXPECT_LT(r.max_valid_err(), 0.03);
}

// --- 2. IMU outages ------------------------------------------------------------------------

class ImuDropout : public ::testing::TestWithParam<double> {};

TEST_P(ImuDropout, DegradedThenReinitialisedWithinBounds) {
  const double len = GetParam();
  FaultPlan plan;
  plan.drop_imu = [len](double t) { return t >= 6.0 && t < 6.0 + len; };
  LidarInertialOdometry* lio = nullptr;
  const FaultRun r = room_run(plan, 6.0 + len + 6.0, nullptr, &lio);
  char name[64];
  std::snprintf(name, sizeof name, "IMU dropout %.0f s", len);
  print(name, r, 6.0 + len + 2.0);
  bool outage_reported = false;
  for (const auto& f : r.frames)
    if (f.t > 6.3 && f.t < 6.0 + len)
      outage_reported = outage_reported || f.health == Health::ImuOutage;
  EXPECT_TRUE(outage_reported);
  EXPECT_TRUE(r.saw(Health::Reinitialising));
  EXPECT_EQ(r.final_health(), Health::Ok) << lio->reason();
  EXPECT_GE(lio->counters().imu_outages, 1);
  EXPECT_EQ(lio->counters().reinits, 1);
  // Every frame reported valid stays close to the truth, during and after the outage.
  EXPECT_LT(r.max_valid_err(), 0.05);
  EXPECT_LT(r.max_valid_att_deg(), 1.0);
}
INSTANTIATE_TEST_SUITE_P(LioFaults, ImuDropout, ::testing::Values(1.0, 3.0));

// --- 3. Clock jumps and outlier stamps ------------------------------------------------------

class ClockJump : public ::testing::TestWithParam<double> {};

TEST_P(ClockJump, DetectedReportedAndReinitialised) {
  const double jump = GetParam();
  FaultPlan plan;
  plan.clock = [jump](double t) {
    return t < 6.0 ? t : t + jump;
  };  // sensor clock steps at t = 6 s
  LidarInertialOdometry* lio = nullptr;
  const FaultRun r = room_run(plan, 14.0, nullptr, &lio);
  char name[64];
  std::snprintf(name, sizeof name, "clock jump %+.1f s", jump);
  print(name, r, 8.0);
  EXPECT_EQ(lio->counters().clock_jumps, 1);
  EXPECT_TRUE(r.saw(Health::ClockJump) || r.saw(Health::Reinitialising));
  EXPECT_EQ(r.final_health(), Health::Ok) << lio->reason();
  EXPECT_LT(r.max_valid_err(), 0.05);
  EXPECT_LT(r.max_valid_att_deg(), 1.0);
  EXPECT_LT(r.final_err(), 0.03);
}
INSTANTIATE_TEST_SUITE_P(LioFaults, ClockJump, ::testing::Values(2.0, -2.0, -100.0, 0.5));

TEST(LioFaults, OneFutureStampedImuSampleIsDroppedNotTheNextOnes) {
  FaultPlan plan;
  plan.outlier_at = 6.0;
  plan.outlier_shift = 1.0;
  LidarInertialOdometry* lio = nullptr;
  const FaultRun r = room_run(plan, 10.0, nullptr, &lio);
  print("one IMU sample stamped +1 s", r);
  EXPECT_EQ(lio->counters().imu_outliers, 1);
  EXPECT_EQ(lio->counters().clock_jumps, 0);
  EXPECT_EQ(lio->counters().imu_outages, 0);
  EXPECT_GE(lio->counters().imu, 10 * 200 - 2);  // every other sample accepted
  EXPECT_EQ(r.final_health(), Health::Ok);
  EXPECT_LT(r.max_valid_err(), 0.03);
  for (const auto& f : r.frames)
    EXPECT_TRUE(pose_valid(f.health)) << "t=" << f.t << " " << to_string(f.health);
}

// --- 4. LiDAR-IMU extrinsics ---------------------------------------------------------------

struct Mount {
  const char* name;
  double roll, pitch, yaw;  ///< [deg] IMU axes in the LiDAR frame
};
class Extrinsic : public ::testing::TestWithParam<Mount> {};

TEST_P(Extrinsic, ConfiguredRotationLeverArmAndTimeOffsetAreApplied) {
  const Mount m = GetParam();
  FaultPlan plan;
  plan.imu_in_lidar.linear() =
      rpy_to_rot(m.roll * M_PI / 180, m.pitch * M_PI / 180, m.yaw * M_PI / 180);
  plan.imu_in_lidar.translation() =
      Eigen::Vector3d(0.011, 0.02329, -0.04412);  // MID360 built-in IMU
  plan.imu_clock_lag = 0.004;
  LidarInertialOdometry* lio = nullptr;
  const FaultRun r = room_run(plan, 15.0, nullptr, &lio);
  print(m.name, r);
  EXPECT_EQ(r.final_health(), Health::Ok);
  EXPECT_LT(r.max_valid_err(), 0.03);
  EXPECT_LT(r.max_valid_att_deg(), 0.5);
}
INSTANTIATE_TEST_SUITE_P(LioFaults, Extrinsic,
                         ::testing::Values(Mount{"pitch 2 deg", 0, 2, 0},
                                           Mount{"pitch 10 deg", 0, 10, 0},
                                           Mount{"yaw 90 deg", 0, 0, 90},
                                           Mount{"inverted", 180, 0, 0}),
                         [](const auto& i) {
                           std::string n = i.param.name;
                           for (auto& c : n)
                             c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
                           return n;
                         });
