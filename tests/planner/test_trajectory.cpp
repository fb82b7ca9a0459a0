// Reference trajectories: shapes, footprints, speed profile, file paths, bad configs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "peral/planner/trajectory_generator.hpp"

using namespace peral::planner;

namespace {

struct Box {
  double x0{1e9}, x1{-1e9}, y0{1e9}, y1{-1e9};
};
Box bbox(const TrajectoryResult& r) {
  Box b;
  for (const auto& s : r.samples) {
    b.x0 = std::min(b.x0, s.x), b.x1 = std::max(b.x1, s.x), b.y0 = std::min(b.y0, s.y),
    b.y1 = std::max(b.y1, s.y);
  }
  return b;
}

/// Positions, yaw, v and w agree with each other (finite differences) and the profile is smooth.
void expect_consistent(const TrajectoryResult& r, const TrajectoryConfig& c) {
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_GT(r.samples.size(), 10u);
  EXPECT_DOUBLE_EQ(r.samples.front().v, 0.0);
  EXPECT_NEAR(r.samples.back().v, 0.0, 1e-9);
  double vmax = 0.0;
  for (std::size_t k = 1; k + 1 < r.samples.size(); ++k) {
    const auto &a = r.samples[k - 1], &b = r.samples[k + 1], &m = r.samples[k];
    const double dt = b.t - a.t;
    ASSERT_NEAR(std::hypot(b.x - a.x, b.y - a.y) / dt, m.v, 0.01) << k;
    if (m.v > 0.1) {
      ASSERT_NEAR(std::remainder(std::atan2(b.y - a.y, b.x - a.x) - m.yaw, 2 * std::numbers::pi),
                  0.0, 0.02)
          << k;
    }
    ASSERT_LE(std::abs(b.v - a.v) / dt, c.accel * 1.01) << k;
    vmax = std::max(vmax, m.v);
  }
  EXPECT_NEAR(vmax, c.speed, 1e-6);
}

}  // namespace

TEST(TrajectoryGenerator, Figure8HasTwoTangentOneMetreCircles) {
  TrajectoryConfig c;
  c.shape = "figure8";
  c.speed = 0.5;
  c.laps = 2;
  const auto r = TrajectoryGenerator::generate(c);
  expect_consistent(r, c);
  EXPECT_NEAR(r.length, 2 * (2 * std::numbers::pi * 0.5 * 2), 1e-3);  // 2 laps of two circles
  const Box b = bbox(r);
  EXPECT_NEAR(b.x1 - b.x0, 1.0, 0.005);  // 1 x 2 m footprint
  EXPECT_NEAR(b.y1 - b.y0, 2.0, 0.005);
  EXPECT_NEAR(r.samples.back().x, 0.0, 1e-6);
  EXPECT_NEAR(r.samples.back().y, 0.0, 1e-6);
  // Curvature +-2 1/m (radius 0.5) while cruising: both signs occur.
  double wmin = 0, wmax = 0;
  for (const auto& s : r.samples)
    if (std::abs(s.v - 0.5) < 1e-9) wmin = std::min(wmin, s.w), wmax = std::max(wmax, s.w);
  EXPECT_NEAR(wmax, 1.0, 0.01);
  EXPECT_NEAR(wmin, -1.0, 0.01);
  EXPECT_NEAR(r.duration, r.length / 0.5 + std::numbers::pi * 0.5 / (2 * c.accel), 1e-6);
}

TEST(TrajectoryGenerator, CircleAndOvalShapes) {
  TrajectoryConfig c;
  c.shape = "circle";
  c.speed = 0.4;
  auto r = TrajectoryGenerator::generate(c);
  expect_consistent(r, c);
  for (const auto& s : r.samples) ASSERT_NEAR(std::hypot(s.x, s.y - 1.0), 1.0, 1e-4);
  c.shape = "oval";
  c.speed = 0.6;
  r = TrajectoryGenerator::generate(c);
  expect_consistent(r, c);
  const Box b = bbox(r);
  EXPECT_NEAR(b.x1 - b.x0, 4.0, 0.005);
  EXPECT_NEAR(b.y1 - b.y0, 2.0, 0.005);
}

TEST(TrajectoryGenerator, OriginAndHeadingPlaceTheShape) {
  TrajectoryConfig c;
  c.shape = "circle";
  c.origin_x = 2.0;
  c.origin_y = -1.0;
  c.heading = std::numbers::pi / 2;
  const auto r = TrajectoryGenerator::generate(c);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.samples.front().x, 2.0, 1e-9);
  EXPECT_NEAR(r.samples.front().y, -1.0, 1e-9);
  EXPECT_NEAR(r.samples[5].yaw, std::numbers::pi / 2, 0.02);
  for (const auto& s : r.samples)
    ASSERT_NEAR(std::hypot(s.x - 1.0, s.y + 1.0), 1.0, 1e-4);  // centre to the left
}

TEST(TrajectoryGenerator, PathFromCsvFile) {
  const std::string path = ::testing::TempDir() + "/peral_path.csv";
  {
    std::ofstream f(path);
    f << "x,y\n0,0\n1,0\n# comment\n2,1\n3,1\n";
  }
  TrajectoryConfig c;
  c.shape = "file";
  c.file = path;
  const auto r = TrajectoryGenerator::generate(c);
  expect_consistent(r, c);
  EXPECT_NEAR(r.samples.back().x, 3.0, 1e-6);
  EXPECT_NEAR(r.samples.back().y, 1.0, 1e-6);
  {
    std::ofstream f(path);
    f << "0,0\n1,zero\n";
  }
  const auto bad = TrajectoryGenerator::generate(c);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find(":2:"), std::string::npos) << bad.error;
  std::remove(path.c_str());
}

TEST(TrajectoryGenerator, BadConfigsNameTheField) {
  TrajectoryConfig c;
  c.shape = "square";
  EXPECT_NE(TrajectoryGenerator::generate(c).error.find("shape"), std::string::npos);
  c.shape = "circle";
  c.speed = 0.0;
  EXPECT_NE(TrajectoryGenerator::generate(c).error.find("speed"), std::string::npos);
  c.speed = std::nan("");
  EXPECT_FALSE(TrajectoryGenerator::generate(c).ok);
  c.speed = 0.5;
  c.laps = 0;
  EXPECT_NE(TrajectoryGenerator::generate(c).error.find("laps"), std::string::npos);
  c.laps = 1;
  c.shape = "file";
  c.file = "/nonexistent/path.csv";
  EXPECT_NE(TrajectoryGenerator::generate(c).error.find("/nonexistent/path.csv"),
            std::string::npos);
}

TEST(TrajectoryGenerator, ShortPathLowersCruiseSpeed) {
  const std::string path = ::testing::TempDir() + "/peral_short.csv";
  {
    std::ofstream f(path);
    f << "0,0\n0.3,0\n";
  }
  TrajectoryConfig c;
  c.shape = "file";
  c.file = path;
  const auto r = TrajectoryGenerator::generate(c);
  ASSERT_TRUE(r.ok) << r.error;
  double vmax = 0;
  for (const auto& s : r.samples) vmax = std::max(vmax, s.v);
  EXPECT_LT(vmax, c.speed);
  EXPECT_NEAR(r.samples.back().x, 0.3, 1e-6);
  std::remove(path.c_str());
}
