// Encoder model of a rotating LiDAR mount: points seen by the spinning sensor come out at their
// fixed mount-frame positions.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "peral/lidar_ingest/mount_derotator.hpp"

using namespace peral::lidar_ingest;

namespace {
// What a sensor spinning by angle(t) = rate * t about `axis` sees of the fixed point P at time t.
RawPoint seen(const Eigen::Vector3d& P, const Eigen::Vector3d& axis, double angle, float t) {
  const Eigen::Vector3d p = Eigen::AngleAxisd(angle, axis.normalized()).inverse() * P;
  return {float(p.x()), float(p.y()), float(p.z()), 1.f, t};
}
}  // namespace

TEST(MountDerotator, SpinningSensorPointComesOutAtItsFixedFramePosition) {
  const Eigen::Vector3d axis(1.0, 0.2, -0.1);
  const double rate = 1.3, stamp = 12.4;  // [rad/s], [s]: several turns already done
  MountDerotator d({{axis.x(), axis.y(), axis.z()}, rate});
  ASSERT_TRUE(d.enabled());
  const Eigen::Vector3d P1(3.0, 1.0, 0.5), P2(-1.0, 2.0, -0.3);
  std::vector<RawPoint> pts;
  for (float t : {0.0f, 0.03f, 0.07f, 0.099f}) {
    pts.push_back(seen(P1, axis, rate * (stamp + t), t));
    pts.push_back(seen(P2, axis, rate * (stamp + t), t));
  }
  // The raw points really differ (the sensor turned ~7 deg within the frame).
  EXPECT_GT((Eigen::Vector3f(pts[0].x, pts[0].y, pts[0].z) -
             Eigen::Vector3f(pts[6].x, pts[6].y, pts[6].z))
                .norm(),
            0.05f);
  EXPECT_EQ(d.apply(stamp, pts), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d& P = i % 2 ? P2 : P1;
    EXPECT_NEAR(pts[i].x, P.x(), 1e-4) << i;
    EXPECT_NEAR(pts[i].y, P.y(), 1e-4) << i;
    EXPECT_NEAR(pts[i].z, P.z(), 1e-4) << i;
    EXPECT_EQ(pts[i].intensity, 1.f);
  }
}

TEST(MountDerotator, EpochSizedStampsKeepPrecision) {
  const double rate = 2.0, stamp = 1.7e9 + 0.25;
  MountDerotator d({{0, 0, 1}, rate});
  std::vector<RawPoint> pts{seen({2, 0, 0}, {0, 0, 1}, d.angle(stamp + 0.05), 0.05f)};
  d.apply(stamp, pts);
  EXPECT_NEAR(pts[0].x, 2.0, 1e-3);
  EXPECT_NEAR(pts[0].y, 0.0, 1e-3);
}

TEST(MountDerotator, ZeroAxisIsNoMountAndBadTimesAreLeftAlone) {
  MountDerotator off;
  EXPECT_FALSE(off.enabled());
  std::vector<RawPoint> pts{{1, 2, 3, 1, 0.01f}};
  EXPECT_EQ(off.apply(5.0, pts), 0u);
  EXPECT_EQ(pts[0].x, 1.f);
  MountDerotator on({{1, 0, 0}, 1.0});
  pts.push_back({1, 2, 3, 1, NAN});
  EXPECT_EQ(on.apply(5.0, pts), 1u);
  EXPECT_EQ(pts[1].y, 2.f);  // untouched; the filter drops it as bad_time
  EXPECT_NE(pts[0].y, 2.f);
}
