// Component level on simulator data: the recorded MCAP file is played by the real player
// component (as `peral play` does) into the real lidar_ingest and odometry plugins in the
// lockstep harness; odom must follow the truth recorded in the same file.
#include <gtest/gtest.h>

#include "harness.hpp"
#include "peral/convert.hpp"
#include "peral/odometry/so3.hpp"
#include "sim_recordings.hpp"

using namespace peral;
using namespace peral::odometry;

TEST(OdometryPipeline, RecordedLabFramesThroughIngestAndOdometry) {
  const test::SimRun rec = test::cached_recording("lab_fig8_exc_on");
  const double T = 20.0;  // [s] of the 60 s run keeps the test short
  const Eigen::Isometry3d L0 = rec.initial_lidar;
  const Eigen::Vector3d ypr = L0.rotation().eulerAngles(2, 1, 0);
  char params[256];
  std::snprintf(params, sizeof params, "initial_pose: [%.9f, %.9f, %.9f, %.9f, %.9f, %.9f]",
                L0.translation().x(), L0.translation().y(), L0.translation().z(), ypr[2], ypr[1],
                ypr[0]);
  peral::testing::Harness h;
  h.add("player", "play",
        "{file: '" + test::cached_recording_path("lab_fig8_exc_on") +
            "', topics: [lidar/raw, imu], exit_at_end: false}");
  h.add("lidar_ingest", "ingest", "{}");
  h.add("odometry", "odom", params);
  auto& odom = h.record<nav_msgs::msg::Odometry>("odom");
  auto& registered = h.record<sensor_msgs::msg::PointCloud2>("cloud/registered", Qos::sensor());
  h.start();
  h.run_for(T);
  ASSERT_FALSE(h.failed("play"));
  ASSERT_FALSE(h.failed("ingest"));
  ASSERT_FALSE(h.failed("odom"));
  ASSERT_GT(odom.size(), 180u);
  EXPECT_GT(registered.size(), 180u);
  double se = 0;
  for (const auto& r : odom) {
    const test::TruthSample truth = rec.truth_at(from_msg(r.msg->header().stamp()).sec());
    const Eigen::Isometry3d P = to_eigen(r.msg->pose().pose());
    se += (P.translation() - truth.pivot()).squaredNorm();
    EXPECT_LT(so3_log(truth.lidar.rotation().transpose() * P.rotation()).norm() * 180 / M_PI, 1.0);
  }
  const double ate = std::sqrt(se / static_cast<double>(odom.size()));
  std::printf("pipeline: %zu odom, ATE %.4f m\n", odom.size(), ate);
  EXPECT_LT(ate, 0.03);
}
