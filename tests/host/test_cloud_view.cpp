// CloudView never reads out of bounds: malformed PointCloud2 is rejected with a reason.
#include <gtest/gtest.h>

#include "peral/pointcloud.hpp"

TEST(CloudView, RoundTripPackedLayout) {
  std::vector<peral::PointXYZIT> pts{{1, 2, 3, 4, 0.01f}, {5, 6, 7, 8, 0.02f}};
  auto m = peral::make_cloud(pts, "lidar", 1, 2);
  auto v = peral::CloudView::make(m);
  ASSERT_TRUE(v);
  ASSERT_EQ(v->size(), 2u);
  EXPECT_NE(v->packed(), nullptr);
  EXPECT_FLOAT_EQ(v->xyz(1).y(), 6.f);
  EXPECT_FLOAT_EQ(v->time(1), 0.02f);
}

TEST(CloudView, RejectsMalformed) {
  std::vector<peral::PointXYZIT> pts(10);
  std::string why;
  auto m = peral::make_cloud(pts, "lidar", 0, 0);
  m.data().resize(100);  // truncated
  EXPECT_FALSE(peral::CloudView::make(m, &why));
  EXPECT_NE(why.find("truncated"), std::string::npos) << why;

  m = peral::make_cloud(pts, "lidar", 0, 0);
  m.fields().erase(m.fields().begin() + 1);  // no y
  EXPECT_FALSE(peral::CloudView::make(m, &why));
  EXPECT_NE(why.find("'y' missing"), std::string::npos) << why;

  m = peral::make_cloud(pts, "lidar", 0, 0);
  m.fields()[2].datatype(8);  // z as float64
  EXPECT_FALSE(peral::CloudView::make(m, &why));
  EXPECT_NE(why.find("not a single float32"), std::string::npos) << why;

  m = peral::make_cloud(pts, "lidar", 0, 0);
  m.width(4'000'000'000u);
  m.height(1000);
  EXPECT_FALSE(peral::CloudView::make(m, &why));
  EXPECT_NE(why.find("absurd"), std::string::npos) << why;

  m = peral::make_cloud(pts, "lidar", 0, 0);
  m.fields()[4].offset(18);  // t straddles the point end
  EXPECT_FALSE(peral::CloudView::make(m, &why));
  EXPECT_NE(why.find("outside point_step"), std::string::npos) << why;
}
