// FrameSync: a frame is released when the IMU covers its last point, or after max_wait on a
// timer tick; the newest max_pending frames are kept while the IMU stalls.
#include <gtest/gtest.h>

#include "peral/odometry/frame_sync.hpp"

using namespace peral::odometry;

namespace {
constexpr std::int64_t kMs = 1'000'000;  // [ns]

LidarFrame frame(double stamp, float last_t) {
  LidarFrame f;
  f.stamp = stamp;
  f.points = {{Eigen::Vector3f(1, 0, 0), 0.f, 1.f},
              {Eigen::Vector3f(2, 0, 0), last_t, 1.f},
              {Eigen::Vector3f(3, 0, 0), last_t / 2, 1.f}};  // the latest point need not be last
  return f;
}
}  // namespace

TEST(FrameSync, WaitsUntilTheImuCoversTheLastPoint) {
  FrameSync s;
  s.push(frame(10.0, 0.1f), 0);
  EXPECT_FALSE(s.pop(10.05, 1 * kMs, false));  // IMU at 10.05 s, frame ends at 10.1 s
  auto r = s.pop(10.2, 2 * kMs, false);
  ASSERT_TRUE(r);
  EXPECT_DOUBLE_EQ(r->frame.stamp, 10.0);
  EXPECT_EQ(r->arrived_ns, 0);
  EXPECT_EQ(s.size(), 0u);
}

TEST(FrameSync, ReleasesAFrameThatWaitedTooLongOnlyOnTimeout) {
  FrameSync s({.max_wait = 0.05, .max_pending = 3});
  s.push(frame(1.0, 0.1f), 100 * kMs);
  EXPECT_FALSE(s.pop(0.0, 160 * kMs, false));  // waited 60 ms, but no timeout check
  EXPECT_FALSE(s.pop(0.0, 150 * kMs, true));   // exactly max_wait: not longer
  EXPECT_TRUE(s.pop(0.0, 151 * kMs, true));
}

TEST(FrameSync, KeepsTheNewestFramesInOrderWhileTheImuStalls) {
  FrameSync s({.max_wait = 0.05, .max_pending = 3});
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.push(frame(i, 0.1f), i * 100 * kMs), i >= 3) << i;
  EXPECT_EQ(s.dropped(), 2);
  EXPECT_EQ(s.size(), 3u);
  for (int i = 2; i < 5; ++i) {
    auto r = s.pop(100.0, 0, false);
    ASSERT_TRUE(r);
    EXPECT_DOUBLE_EQ(r->frame.stamp, i);
  }
  EXPECT_FALSE(s.pop(100.0, 0, false));
}
