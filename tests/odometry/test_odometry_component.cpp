// Component level: the odometry plugin in the lockstep harness, fed synthetic IMU and frames;
// odom close to truth, odom/fast at IMU rate, cloud/registered in world, dropout -> degraded.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <random>

#include "harness.hpp"
#include "peral/convert.hpp"
#include "peral/odometry/so3.hpp"
#include "peral/pointcloud.hpp"
#include "synthetic_world.hpp"

using namespace peral;
using namespace peral::odometry;
using namespace peral::odometry::test;

namespace {

sensor_msgs::msg::Imu imu_msg(const ImuSample& s) {
  sensor_msgs::msg::Imu m;
  m.header(make_header(Time::from_sec(s.t), "lidar"));
  m.angular_velocity(to_msg_vec(s.gyro));
  m.linear_acceleration(to_msg_vec(s.acc));
  return m;
}

sensor_msgs::msg::PointCloud2 cloud_msg(const LidarFrame& f) {
  std::vector<PointXYZIT> pts;
  for (const auto& p : f.points) pts.push_back({p.p.x(), p.p.y(), p.p.z(), p.intensity, p.t});
  const auto st = to_msg(Time::from_sec(f.stamp));
  return make_cloud(pts, "lidar", st.sec(), st.nanosec());
}

std::string params_for(const Trajectory& traj, const std::string& extra = "") {
  const Pose P = traj(0);
  const Eigen::Vector3d e = P.R.eulerAngles(2, 1, 0);  // yaw, pitch, roll
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "initial_pose: [%.9f, %.9f, %.9f, %.9f, %.9f, %.9f]\npivot_in_lidar: [0, 0, -0.175]\n",
      P.p.x(), P.p.y(), P.p.z(), e[2], e[1], e[0]);
  return buf + extra;
}

double counter(const msg::Diagnostics& d, const std::string& name) {
  for (const auto& c : d.counters())
    if (c.name() == name) return c.value();
  return -1;
}

/// [m] Distance of an odom pose from the true pivot (0.175 m below the LiDAR) at its stamp.
double pivot_error(const Trajectory& traj, const nav_msgs::msg::Odometry& m) {
  const Pose P = traj(from_msg(m.header().stamp()).sec());
  return (to_eigen(m.pose().pose()).translation() - (P.p + P.R * Eigen::Vector3d(0, 0, -0.175)))
      .norm();
}

/// Drive the harness for T seconds; frames in [drop_from, drop_to) are not sent; `edit` may
/// change each frame before it is sent.
void drive(peral::testing::Harness& h, const Trajectory& traj, double T, double drop_from = 1e9,
           double drop_to = 1e9, double imu_gap_from = 1e9, double imu_gap_to = 1e9,
           const std::function<void(LidarFrame&)>& edit = {}) {
  SyntheticWorld world;
  std::mt19937 rng(3);
  FrameOptions fo;
  fo.points = 3000;
  fo.range_noise = 0.01;
  int frame = 0;
  for (int k = 0; k * 0.005 <= T + 1e-9; ++k) {
    const double t = k * 0.005;
    if (t < imu_gap_from || t >= imu_gap_to)
      h.inject("imu", imu_msg(imu_at(traj, t)), Qos::sensor(200));
    const double t0 = frame * 0.1;
    if (t + 1e-9 >= t0 + 0.1) {
      if (t0 < drop_from || t0 >= drop_to) {
        LidarFrame f = make_frame(world, traj, t0, fo, rng);
        if (edit) edit(f);
        h.inject("lidar/points", cloud_msg(f), Qos::sensor());
      }
      ++frame;
    }
    h.run_for(0.005);
  }
}

}  // namespace

TEST(OdometryComponent, TracksSyntheticMotion) {
  const Trajectory traj = wobbly_figure8(1.0, 0.7, 1.0);
  peral::testing::Harness h;
  h.add("odometry", "odom", params_for(traj));
  auto& odom = h.record<nav_msgs::msg::Odometry>("odom");
  auto& fast = h.record<nav_msgs::msg::Odometry>("odom/fast", Qos::sensor(20));
  auto& cloud = h.record<sensor_msgs::msg::PointCloud2>("cloud/registered", Qos::sensor());
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  drive(h, traj, 8.0);
  ASSERT_FALSE(h.failed("odom"));
  ASSERT_GT(odom.size(), 65u);
  ASSERT_GT(fast.size(), 1300u);  // IMU rate after the 0.5 s initialisation
  double se = 0, max_e = 0;
  for (const auto& r : odom) {
    const double t = from_msg(r.msg->header().stamp()).sec();
    const Pose P = traj(t);
    const Eigen::Vector3d pivot_true = P.p + P.R * Eigen::Vector3d(0, 0, -0.175);
    const Eigen::Isometry3d T = to_eigen(r.msg->pose().pose());
    const double e = (T.translation() - pivot_true).norm();
    se += e * e;
    max_e = std::max(max_e, e);
    EXPECT_LT(so3_log(P.R.transpose() * T.rotation()).norm(), 0.02);
  }
  const double rmse = std::sqrt(se / static_cast<double>(odom.size()));
  std::printf("component: %zu odom, %zu fast, ATE %.4f m, max %.4f m\n", odom.size(), fast.size(),
              rmse, max_e);
  EXPECT_LT(rmse, 0.03);
  const auto& last = *odom.back().msg;
  EXPECT_EQ(last.header().frame_id(), "world");
  EXPECT_GT(last.pose().covariance()[0], 0.0);
  EXPECT_LT(last.pose().covariance()[0], 1e-2);
  EXPECT_GT(last.pose().covariance()[35], 0.0);
  // The fast output agrees with the truth as well (between frames it is pure IMU propagation).
  const auto& f = *fast.back().msg;
  const Pose Pf = traj(from_msg(f.header().stamp()).sec());
  EXPECT_LT(
      (to_eigen(f.pose().pose()).translation() - (Pf.p + Pf.R * Eigen::Vector3d(0, 0, -0.175)))
          .norm(),
      0.05);
  ASSERT_GT(cloud.size(), 60u);
  EXPECT_EQ(cloud.back().msg->header().frame_id(), "world");
  auto v = CloudView::make(*cloud.back().msg);
  ASSERT_TRUE(v.has_value());
  // Registered points lie on the room: inside the box, some on the floor z = 0.
  int floor = 0;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const auto p = v->xyz(i);
    EXPECT_GT(p.z(), -0.1f);
    EXPECT_LT(p.z(), 3.1f);
    floor += std::abs(p.z()) < 0.05f;
  }
  EXPECT_GT(floor, 100);
  ASSERT_FALSE(diag.empty());
  EXPECT_GT(counter(*diag.back().msg, "inliers"), 100);
  EXPECT_EQ(diag.back().msg->level(), 0);
}

TEST(OdometryComponent, LidarDropoutReportsDegradedAndRecovers) {
  const Trajectory traj = wobbly_figure8(1.0, 0.4, 0.5);
  peral::testing::Harness h;
  h.add("odometry", "odom", params_for(traj, "max_coast: 0.5\n"));
  auto& fast = h.record<nav_msgs::msg::Odometry>("odom/fast", Qos::sensor(20));
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  drive(h, traj, 6.0, 3.0, 4.0);  // frames lost for 1 s
  ASSERT_FALSE(h.failed("odom"));
  bool degraded_diag = false, degraded_cov = false;
  for (const auto& d : diag)
    if (d.msg->text().find("degraded") != std::string::npos && d.msg->level() == 2)
      degraded_diag = true;
  for (const auto& f : fast)
    if (f.msg->pose().covariance()[0] >= 1e5) degraded_cov = true;
  EXPECT_TRUE(degraded_diag);
  EXPECT_TRUE(degraded_cov);
  // Recovered: the last outputs are valid again.
  EXPECT_LT(fast.back().msg->pose().covariance()[0], 1.0);
  EXPECT_EQ(counter(*diag.back().msg, "recoveries"), 1);
}

TEST(OdometryComponent, BadParamsNameTheKey) {
  peral::testing::Harness h;
  try {
    h.add("odometry", "odom", "initial_pose: [1, 2, 3]");
    FAIL() << "expected a config error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("initial_pose"), std::string::npos) << e.what();
  }
}

TEST(OdometryComponent, ImuGapAndStaleFramesAreCountedNotFatal) {
  const Trajectory traj = wobbly_figure8(1.0, 0.5, 0.5);
  peral::testing::Harness h;
  h.add("odometry", "odom", params_for(traj));
  auto& odom = h.record<nav_msgs::msg::Odometry>("odom");
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  drive(h, traj, 3.0, 1e9, 1e9, 2.0, 2.12);  // 120 ms without IMU
  ASSERT_FALSE(diag.empty());
  const double backwards0 = counter(*diag.back().msg, "frames_time_backwards");
  // A frame from the past and a malformed one.
  SyntheticWorld world;
  std::mt19937 rng(9);
  h.inject("lidar/points", cloud_msg(make_frame(world, traj, 1.0, {}, rng)), Qos::sensor());
  auto bad = cloud_msg(make_frame(world, traj, 3.0, {}, rng));
  bad.fields().pop_back();
  bad.fields().pop_back();
  bad.fields().pop_back();  // x, y only: "field 'z' missing"
  h.inject("lidar/points", bad, Qos::sensor());
  h.run_for(0.1);
  ASSERT_FALSE(h.failed("odom"));
  ASSERT_FALSE(diag.empty());
  const auto& d = *diag.back().msg;
  EXPECT_GE(counter(d, "imu_gaps"), 1);
  EXPECT_EQ(counter(d, "frames_time_backwards"), backwards0 + 1);
  EXPECT_NE(d.text().find("malformed"), std::string::npos);
  EXPECT_EQ(counter(d, "frames_malformed"), 1);
  EXPECT_LT(pivot_error(traj, *odom.back().msg), 0.03);
}

TEST(OdometryComponent, ImuOutageIsReportedDegraded) {
  const Trajectory traj = wobbly_figure8(1.0, 0.5, 0.5);
  peral::testing::Harness h;
  h.add("odometry", "odom", params_for(traj, "max_coast: 0.5\n"));
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  drive(h, traj, 2.0);
  h.run_for(1.0);  // nothing arrives any more
  ASSERT_FALSE(h.failed("odom"));
  bool reported = false;
  for (const auto& d : diag)
    reported =
        reported || (d.msg->level() == 2 && d.msg->text().find("imu_outage") != std::string::npos);
  EXPECT_TRUE(reported);
}

// A lidar/points sample from outside with points no voxel can hold (NaN, infinite, 1e30 m,
// 2^21 voxels away): they are dropped and counted (points_refused), never converted to a voxel
// index (undefined behaviour for such values), and tracking on the remaining points holds.
TEST(OdometryComponent, HostilePointsAreRefusedCountedAndTrackingHolds) {
  const Trajectory traj = wobbly_figure8(1.0, 0.5, 0.5);
  peral::testing::Harness h;
  h.add("odometry", "odom", params_for(traj));
  auto& odom = h.record<nav_msgs::msg::Odometry>("odom");
  auto& diag = h.record<msg::Diagnostics>("diagnostics");
  h.start();
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity(), 1e30f, -1e30f, 2.1e6f};
  int edited = 0;
  drive(h, traj, 3.0, 1e9, 1e9, 1e9, 1e9, [&](LidarFrame& f) {
    for (std::size_t i = 0; i < f.points.size(); i += 50)  // 2 % of each frame
      f.points[i].p[static_cast<Eigen::Index>(i % 3)] = bad[(i / 50) % 5];
    ++edited;
  });
  ASSERT_FALSE(h.failed("odom"));
  ASSERT_FALSE(diag.empty());
  const auto& d = *diag.back().msg;
  // 60 per frame; frames before the IMU initialisation are not processed.
  EXPECT_GE(counter(d, "points_refused"), 60 * (edited / 2)) << edited << " frames";
  EXPECT_LE(counter(d, "points_refused"), 60 * edited);
  EXPECT_EQ(counter(d, "frames_malformed"), 0);
  ASSERT_FALSE(odom.empty());
  EXPECT_LT(pivot_error(traj, *odom.back().msg), 0.03);
}
