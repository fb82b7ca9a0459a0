// Goal planning: OctoMap -> costmap (height band, inflation, slopes) -> A*, and clear statuses.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "peral/planner/astar_planner.hpp"
#include "peral/planner/costmap_builder.hpp"

using namespace peral::planner;

namespace {

constexpr double kRes = 0.05;

void add_box(octomap::OcTree& t, double x0, double x1, double y0, double y1, double z0, double z1) {
  for (double x = x0 + kRes / 2; x < x1; x += kRes)
    for (double y = y0 + kRes / 2; y < y1; y += kRes)
      for (double z = z0 + kRes / 2; z < z1; z += kRes)
        t.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
}

/// 8 x 5 m room floor (z 0..0.05) with walls; optionally a dividing wall at x = 4 with a gap.
octomap::OcTree room(bool gap, bool divider = true) {
  octomap::OcTree t(kRes);
  add_box(t, 0, 8, 0, 5, 0, 0.05);
  add_box(t, 0, 8, 0, 0.1, 0, 1.0);
  add_box(t, 0, 8, 4.9, 5, 0, 1.0);
  add_box(t, 0, 0.1, 0, 5, 0, 1.0);
  add_box(t, 7.9, 8, 0, 5, 0, 1.0);
  if (divider) {
    add_box(t, 3.9, 4.1, 0, gap ? 3.8 : 5, 0, 1.0);
    if (gap) add_box(t, 3.9, 4.1, 4.6, 5, 0, 1.0);
  }
  return t;
}

CostmapConfig cfg() {
  CostmapConfig c;
  c.robot_radius = 0.15;
  return c;
}

double min_clearance(const Costmap& m, const std::vector<Point2>& path) {
  double d = 1e9;
  for (const auto& p : path) {
    int i, j;
    EXPECT_TRUE(m.to_index(p.x, p.y, i, j));
    d = std::min(d, m.distance(i, j));
  }
  return d;
}

}  // namespace

TEST(AStarPlanner, FindsPathThroughTheGapWithClearance) {
  const auto tree = room(true);
  CostmapStats st;
  const Costmap m = CostmapBuilder::build(tree, cfg(), &st);
  EXPECT_GT(st.lethal, 0);
  EXPECT_GT(st.free, 0);
  const PlanResult r = AStarPlanner::plan(m, {1.0, 1.0}, {7.0, 1.0});
  ASSERT_EQ(r.status, PlanStatus::Ok) << r.text;
  EXPECT_GT(r.length, 6.0 + 2.0);  // detour through the gap at y ~ 4.2
  bool through_gap = false;
  for (const auto& p : r.path)
    if (std::abs(p.x - 4.0) < 0.1) through_gap = p.y > 3.8 && p.y < 4.6;
  EXPECT_TRUE(through_gap);
  EXPECT_GE(min_clearance(m, r.path), 0.15 - 1e-6);
  EXPECT_FALSE(AStarPlanner::blocked(m, r.path));
  EXPECT_NEAR(r.path.back().x, 7.0, 1e-9);
}

TEST(AStarPlanner, ClearStatusesForUnreachableOutsideAndBlockedGoals) {
  const Costmap closed = CostmapBuilder::build(room(false), cfg());
  PlanResult r = AStarPlanner::plan(closed, {1.0, 1.0}, {7.0, 1.0});
  EXPECT_EQ(r.status, PlanStatus::Unreachable);
  EXPECT_NE(r.text.find("no path"), std::string::npos);
  r = AStarPlanner::plan(closed, {1.0, 1.0}, {20.0, 1.0});
  EXPECT_EQ(r.status, PlanStatus::GoalOutside);
  EXPECT_NE(r.text.find("outside"), std::string::npos);
  r = AStarPlanner::plan(closed, {1.0, 1.0}, {4.0, 1.0});  // inside the wall
  EXPECT_EQ(r.status, PlanStatus::GoalBlocked);
  r = AStarPlanner::plan(closed, {1.0, 1.0}, {3.82, 1.0});  // 0.1 m from the wall
  EXPECT_EQ(r.status, PlanStatus::GoalBlocked);
  r = AStarPlanner::plan(closed, {-5.0, 1.0}, {2.0, 1.0});
  EXPECT_EQ(r.status, PlanStatus::StartOutside);
}

TEST(AStarPlanner, PathBecomesBlockedWhenTheMapChanges) {
  auto tree = room(true);
  const PlanResult r =
      AStarPlanner::plan(CostmapBuilder::build(tree, cfg()), {1.0, 1.0}, {7.0, 1.0});
  ASSERT_EQ(r.status, PlanStatus::Ok);
  add_box(tree, 3.9, 4.1, 3.8, 4.6, 0, 1.0);  // close the gap
  const Costmap m2 = CostmapBuilder::build(tree, cfg());
  EXPECT_TRUE(AStarPlanner::blocked(m2, r.path));
  EXPECT_EQ(AStarPlanner::plan(m2, {1.0, 1.0}, {7.0, 1.0}).status, PlanStatus::Unreachable);
}

TEST(CostmapBuilder, HeightBandOverhangsAndLowObstacles) {
  auto tree = room(false, false);
  add_box(tree, 2.0, 2.5, 2.0, 2.5, 0.05, 0.25);  // low obstacle (a lying dummy): lethal
  add_box(tree, 5.0, 6.0, 2.0, 3.0, 0.70, 0.75);  // desk top above the robot: not lethal
  const Costmap m = CostmapBuilder::build(tree, cfg());
  int i, j;
  ASSERT_TRUE(m.to_index(2.25, 2.25, i, j));
  EXPECT_TRUE(m.lethal(i, j));
  ASSERT_TRUE(m.to_index(2.25, 2.58, i, j));  // 0.1 m from it: inside the inflation band
  EXPECT_TRUE(m.blocked(i, j));
  EXPECT_FALSE(m.lethal(i, j));
  ASSERT_TRUE(m.to_index(5.5, 2.5, i, j));
  EXPECT_FALSE(m.blocked(i, j));
  ASSERT_TRUE(m.to_index(1.0, 1.0, i, j));
  EXPECT_EQ(m.cell(i, j), Costmap::Cell::Free);
}

TEST(CostmapBuilder, SlopesAboveTheClimbableLimitAreObstacles) {
  for (double deg : {10.0, 25.0}) {
    octomap::OcTree t(kRes);
    add_box(t, 0, 6, 0, 4, 0, 0.05);
    // Ramp from x = 2 to 3.5 rising at `deg`, top surface voxels only.
    const double g = std::tan(deg * std::numbers::pi / 180.0);
    for (double x = 2.0 + kRes / 2; x < 3.5; x += kRes)
      for (double y = 1.0 + kRes / 2; y < 3.0; y += kRes)
        t.updateNode(octomap::point3d(float(x), float(y), float((x - 2.0) * g)), true);
    CostmapConfig c = cfg();
    c.step_height = 0.3;  // isolate the slope criterion from the ramp's leading edge
    c.max_ground_z = 1.0;
    const Costmap m = CostmapBuilder::build(t, c);
    int i, j;
    ASSERT_TRUE(m.to_index(2.75, 2.0, i, j));
    EXPECT_EQ(m.lethal(i, j), deg > c.max_slope_deg) << deg;
  }
}

// Issue 13: a structurally valid tree from outside may span 2^16 voxels per axis (4e9 cells)
// or hold one pruned leaf of 2^45 voxels; both are refused with a reason, not bad_alloc/hang.
TEST(CostmapBuilder, HostileExtentsAreRefusedWithAReason) {
  octomap::OcTree wide(kRes);
  wide.updateNode(octomap::point3d(-1600.0f, -1600.0f, 0.0f), true);
  wide.updateNode(octomap::point3d(1600.0f, 1600.0f, 0.0f), true);
  CostmapStats st;
  Costmap m = CostmapBuilder::build(wide, cfg(), &st);
  EXPECT_TRUE(m.empty());
  EXPECT_NE(st.rejected.find("more than max_cells"), std::string::npos) << st.rejected;

  // Root with one child, an occupied leaf at depth 1: OctoMap's binary node stream, 2 bytes.
  std::stringstream ss(std::string("\x01\x00", 2), std::ios::in | std::ios::binary);
  octomap::OcTree block(kRes);
  ASSERT_TRUE(block.readBinaryData(ss));
  ASSERT_EQ(block.getNumLeafNodes(), 1u);
  CostmapConfig coarse = cfg();
  coarse.resolution = 200.0;  // few cells: only the voxel walk is too large
  m = CostmapBuilder::build(block, coarse, &st);
  EXPECT_TRUE(m.empty());
  EXPECT_NE(st.rejected.find("max_voxel_visits"), std::string::npos) << st.rejected;

  // A normal map still builds and reports nothing rejected.
  m = CostmapBuilder::build(room(true), cfg(), &st);
  EXPECT_FALSE(m.empty());
  EXPECT_EQ(st.rejected, "");
}

TEST(CostmapBuilder, ParsesOctomapMessagesAndRejectsGarbage) {
  const auto tree = room(true);
  std::stringstream ss;
  tree.writeBinaryData(ss);
  const std::string s = ss.str();
  std::string err;
  auto parsed = CostmapBuilder::parse(std::vector<unsigned char>(s.begin(), s.end()), kRes, &err);
  ASSERT_TRUE(parsed) << err;
  EXPECT_EQ(parsed->size(), tree.size());
  std::stringstream full;
  tree.writeBinaryConst(full);
  const std::string f = full.str();
  EXPECT_TRUE(CostmapBuilder::parse(std::vector<unsigned char>(f.begin(), f.end()), kRes, &err));
  EXPECT_FALSE(CostmapBuilder::parse({}, kRes, &err));
  EXPECT_FALSE(err.empty());
}
