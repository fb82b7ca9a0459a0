// CloudFilter: every drop reason counted, output time-sorted, downsampling modes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "peral/lidar_ingest/cloud_filter.hpp"

using namespace peral::lidar_ingest;

TEST(CloudFilter, DropsEachBadKindAndCountsIt) {
  const float nan = std::numeric_limits<float>::quiet_NaN(),
              inf = std::numeric_limits<float>::infinity();
  std::vector<RawPoint> in{
      {5, 0, 0, 1, 0.00f},      // good
      {nan, 0, 0, 1, 0.01f},    // nonfinite
      {1, inf, 0, 1, 0.01f},    // nonfinite
      {0, 0, 0, 1, 0.02f},      // zero
      {0.05f, 0, 0, 1, 0.02f},  // blind
      {50, 0, 0, 1, 0.03f},     // range
      {0, 0, -0.3f, 1, 0.03f},  // inside the shell sphere (centre z=-0.175, r=0.16)
      {0.02f, 0.0f, -0.1f, 1,
       0.03f},               // inside the mast box... and the sphere? no: |dz|=0.075 < r -> sphere
      {3, 3, 1, 1, -0.01f},  // bad time (negative)
      {3, 3, 1, 1, 0.5f},    // bad time (beyond span)
      {3, 3, 1, 1, nan},     // bad time
      {0, 6, 0, 1, 0.05f},   // good
  };
  CloudFilter f;
  std::vector<RawPoint> out;
  const auto st = f.apply(in, out);
  EXPECT_EQ(st.in, in.size());
  EXPECT_EQ(st.out, 2u);
  EXPECT_EQ(st.nonfinite, 2u);
  EXPECT_EQ(st.zero, 1u);
  EXPECT_EQ(st.blind, 1u);
  EXPECT_EQ(st.range, 1u);
  EXPECT_EQ(st.self, 2u);
  EXPECT_EQ(st.bad_time, 3u);
  EXPECT_EQ(st.in, st.out + st.nonfinite + st.zero + st.blind + st.range + st.self + st.bad_time +
                       st.downsampled);
}

TEST(CloudFilter, MastBoxOnlyWhenEnabled) {
  CloudFilterConfig c;
  c.self_sphere = false;
  c.blind = 0.01;
  std::vector<RawPoint> in{{0.0f, 0.03f, -0.15f, 1, 0.0f}}, out;
  EXPECT_EQ(CloudFilter(c).apply(in, out).self, 1u);
  c.self_box = false;
  EXPECT_EQ(CloudFilter(c).apply(in, out).out, 1u);
}

TEST(CloudFilter, SortsOutOfOrderTimesOrRejectsWhenAsked) {
  std::vector<RawPoint> in{
      {5, 0, 0, 1, 0.03f}, {6, 0, 0, 1, 0.01f}, {7, 0, 0, 1, 0.02f}, {8, 0, 0, 1, 0.0f}};
  CloudFilter f;
  std::vector<RawPoint> out;
  auto st = f.apply(in, out);
  EXPECT_EQ(st.nonmonotonic, 2u);
  EXPECT_TRUE(st.sorted);
  ASSERT_EQ(out.size(), 4u);
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_LE(out[i - 1].t, out[i].t);
  EXPECT_EQ(out[0].x, 8.f);
  CloudFilterConfig c;
  c.reject_nonmonotonic = true;
  st = CloudFilter(c).apply(in, out);
  EXPECT_TRUE(st.rejected);
  EXPECT_TRUE(out.empty());
  EXPECT_NE(st.why.find("monotonic"), std::string::npos);
}

TEST(CloudFilter, DownsamplingModes) {
  std::vector<RawPoint> in;
  for (int i = 0; i < 100; ++i)
    in.push_back({5.0f + 0.001f * float(i), 0, 0, 1,
                  0.001f * float(i)});  // all in one 5 cm voxel... 10 cm span
  CloudFilterConfig c;
  c.downsample = "skip";
  c.skip = 4;
  std::vector<RawPoint> out;
  auto st = CloudFilter(c).apply(in, out);
  EXPECT_EQ(out.size(), 25u);
  EXPECT_EQ(st.downsampled, 75u);
  c.downsample = "voxel";
  c.voxel = 0.05;
  st = CloudFilter(c).apply(in, out);
  EXPECT_GE(out.size(), 2u);
  EXPECT_LE(out.size(), 3u);
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_LT(out[i - 1].t, out[i].t);
}
