// Component level on simulator data: recorded MID360 frames and IMU go through the real
// lidar_ingest and odometry plugins in the lockstep harness; odom must follow the truth.
#include <gtest/gtest.h>

#include "harness.hpp"
#include "peral/convert.hpp"
#include "peral/odometry/so3.hpp"
#include "peral/pointcloud.hpp"
#include "sim_recordings.hpp"

using namespace peral;
using namespace peral::odometry;

TEST(OdometryPipeline, RecordedLabFramesThroughIngestAndOdometry) {
  const Recording rec = test::cached_recording("lab_fig8_exc_on");
  const double T = 20.0;  // [s] of the 60 s run keeps the test short
  const Eigen::Isometry3d L0 = rec.initial_lidar;
  const Eigen::Vector3d ypr = L0.rotation().eulerAngles(2, 1, 0);
  char params[256];
  std::snprintf(params, sizeof params, "initial_pose: [%.9f, %.9f, %.9f, %.9f, %.9f, %.9f]",
                L0.translation().x(), L0.translation().y(), L0.translation().z(), ypr[2], ypr[1],
                ypr[0]);
  peral::testing::Harness h;
  h.add("lidar_ingest", "ingest", "{}");
  h.add("odometry", "odom", params);
  auto& odom = h.record<nav_msgs::msg::Odometry>("odom");
  auto& registered = h.record<sensor_msgs::msg::PointCloud2>("cloud/registered", Qos::sensor());
  h.start();
  std::size_t i = 0, f = 0;
  for (double t = 0.005; t <= T; t += 0.005) {
    while (i < rec.imu.size() && rec.imu[i].t <= t + 1e-9) {
      sensor_msgs::msg::Imu m;
      m.header(make_header(Time::from_sec(rec.imu[i].t), "lidar"));
      m.angular_velocity(to_msg_vec(rec.imu[i].gyro));
      m.linear_acceleration(to_msg_vec(rec.imu[i].acc));
      h.inject("imu", m, Qos::sensor(200));
      ++i;
    }
    // A frame is "received" once its last point has been emitted.
    while (f < rec.frames.size() && rec.frames[f].stamp + 0.1 <= t + 1e-9) {
      std::vector<PointXYZIT> pts;
      pts.reserve(rec.frames[f].points.size());
      for (const auto& p : rec.frames[f].points)
        pts.push_back({p.p.x(), p.p.y(), p.p.z(), p.intensity, p.t});
      const auto st = to_msg(Time::from_sec(rec.frames[f].stamp));
      h.inject("lidar/raw", make_cloud(pts, "lidar", st.sec(), st.nanosec()), Qos::sensor());
      ++f;
    }
    h.run_for(0.005);
  }
  ASSERT_FALSE(h.failed("ingest"));
  ASSERT_FALSE(h.failed("odom"));
  ASSERT_GT(odom.size(), 180u);
  EXPECT_GT(registered.size(), 180u);
  double se = 0;
  for (const auto& r : odom) {
    const TruthSample truth = rec.truth_at(from_msg(r.msg->header().stamp()).sec());
    const Eigen::Isometry3d P = to_eigen(r.msg->pose().pose());
    se += (P.translation() - truth.pivot).squaredNorm();
    EXPECT_LT(so3_log(truth.lidar.rotation().transpose() * P.rotation()).norm() * 180 / M_PI, 1.0);
  }
  const double ate = std::sqrt(se / static_cast<double>(odom.size()));
  std::printf("pipeline: %zu odom, ATE %.4f m\n", odom.size(), ate);
  EXPECT_LT(ate, 0.03);
}
