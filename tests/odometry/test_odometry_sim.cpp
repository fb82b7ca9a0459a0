// Closed tests on simulator recordings: lab figure-8 with and without excitation, corridor drift.
#include <gtest/gtest.h>

#include "lio_replay.hpp"
#include "sim_recordings.hpp"

using namespace peral::odometry;
using namespace peral::odometry::test;

namespace {
ReplayScore score(const std::string& name, const LioConfig& cfg = {}) {
  const SimRun rec = cached_recording(name);
  const ReplayScore s = replay(rec, cfg);
  std::printf(
      "%s: %d/%d frames ok, ATE %.4f m (max %.4f), attitude RMSE %.3f deg, end error %.4f m over "
      "%.2f m (%.3f%%)\n",
      name.c_str(), s.frames_ok, s.frames, s.ate_rmse, s.ate_max, s.att_rmse_deg, s.end_error,
      s.distance, 100 * s.end_error / std::max(1e-9, s.distance));
  return s;
}
// The odometry configured with the extrinsics the scenario placed the simulated IMU with.
LioConfig mounted_imu_config(const Scenario& sc) {
  Eigen::Isometry3d imu_in_lidar = Eigen::Isometry3d::Identity();
  imu_in_lidar.linear() = (Eigen::AngleAxisd(sc.imu_rpy.z(), Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(sc.imu_rpy.y(), Eigen::Vector3d::UnitY()))
                              .toRotationMatrix();
  imu_in_lidar.translation() = sc.imu_lever_arm;
  LioConfig cfg;
  cfg.lidar_in_body = imu_in_lidar.inverse();
  cfg.imu_time_offset = -sc.imu_time_offset;
  return cfg;
}
}  // namespace

TEST(OdometrySim, LabFigure8WithExcitation) {
  const ReplayScore on = score("lab_fig8_exc_on");
  EXPECT_GT(on.frames_ok, on.frames - 15);
  EXPECT_LE(on.ate_rmse, 0.03);
  RecordProperty("ate_rmse_m", std::to_string(on.ate_rmse));
}

TEST(OdometrySim, ExcitationIsNotWorseThanNone) {
  const ReplayScore on = score("lab_fig8_exc_on");
  const ReplayScore off = score("lab_fig8_exc_off");
  std::printf("excitation on: ATE %.4f m, off: %.4f m\n", on.ate_rmse, off.ate_rmse);
  RecordProperty("ate_on_m", std::to_string(on.ate_rmse));
  RecordProperty("ate_off_m", std::to_string(off.ate_rmse));
  EXPECT_LE(off.ate_rmse, 0.03);
  EXPECT_LE(on.ate_rmse, off.ate_rmse + 0.005);  // "not worse", within 5 mm of run-to-run spread
}

TEST(OdometrySim, CorridorDriftBelowHalfPercent) {
  const ReplayScore s = score("corridor_40m");
  EXPECT_GT(s.distance, 38.0);
  EXPECT_LE(s.end_error / s.distance, 0.005);
  RecordProperty("drift_percent", std::to_string(100 * s.end_error / s.distance));
}

// The simulator places its IMU chip with the MID360's lever arm, a 10 deg pitch / 90 deg yaw
// rotation and a 3 ms stamp lag; configured with the matching extrinsics the odometry tracks
// as well as with an aligned IMU.
TEST(OdometrySim, MountedImuWithConfiguredExtrinsics) {
  const ReplayScore with =
      score("lab_fig8_imu_mounted", mounted_imu_config(scenario("lab_fig8_imu_mounted")));
  EXPECT_GT(with.frames_ok, with.frames - 10);
  EXPECT_LE(with.ate_rmse, 0.03);
  EXPECT_LE(with.att_rmse_deg, 0.5);
  RecordProperty("ate_mounted_m", std::to_string(with.ate_rmse));
}

// The MCAP recording the tests replay holds the run as the simulator produced it: replayed from
// the file (stamps in whole nanoseconds, clouds as PointCloud2) the odometry estimates, frame by
// frame, what it estimates from the simulator's output in memory.
TEST(OdometrySim, RecordingReplaysLikeTheSimulatorOutput) {
  const Scenario sc = scenario("lab_fig8_imu_mounted");
  const SimRun live = simulate(sc, 1);
  const SimRun file = cached_recording(sc.name);
  ASSERT_EQ(file.frames.size(), live.frames.size());
  ASSERT_EQ(file.imu.size(), live.imu.size());
  ASSERT_EQ(file.truth.size(), live.truth.size());
  const LioConfig cfg = mounted_imu_config(sc);
  std::vector<Eigen::Vector3d> pa, pb;
  const ReplayScore a =
      replay(live, cfg, {0, 0, -0.047}, [&](const FrameResult& r) { pa.push_back(r.state.p); });
  const ReplayScore b =
      replay(file, cfg, {0, 0, -0.047}, [&](const FrameResult& r) { pb.push_back(r.state.p); });
  ASSERT_EQ(pa.size(), pb.size());
  double worst = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, (pa[i] - pb[i]).norm());
  std::printf(
      "in memory: %d/%d frames ok, ATE %.6f m; from the file: %d/%d, ATE %.6f m; largest "
      "position difference %.3g m\n",
      a.frames_ok, a.frames, a.ate_rmse, b.frames_ok, b.frames, b.ate_rmse, worst);
  EXPECT_EQ(a.frames_ok, b.frames_ok);
  EXPECT_LT(worst, 1e-6);
}
