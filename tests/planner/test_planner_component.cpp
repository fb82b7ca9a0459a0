// The planner plugin in the lockstep harness: reference publication and FINISHED status; goal
// planning on an injected OctoMap with clear UNREACHABLE / OUTSIDE_MAP statuses.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <sstream>

#include "harness.hpp"
#include "peral/convert.hpp"

using peral::Time;
using peral::testing::Harness;
namespace S = peral::msg::PlannerStatus_Constants;

namespace {

void add_box(octomap::OcTree& t, double x0, double x1, double y0, double y1, double z0, double z1) {
  for (double x = x0 + 0.025; x < x1; x += 0.05)
    for (double y = y0 + 0.025; y < y1; y += 0.05)
      for (double z = z0 + 0.025; z < z1; z += 0.05)
        t.updateNode(octomap::point3d(float(x), float(y), float(z)), true);
}

peral::msg::Octomap room_msg(bool gap) {
  octomap::OcTree t(0.05);
  add_box(t, 0, 6, 0, 4, 0, 0.05);
  add_box(t, 2.9, 3.1, 0, gap ? 3.0 : 4, 0, 1.0);
  std::stringstream ss;
  t.writeBinaryData(ss);
  const std::string s = ss.str();
  peral::msg::Octomap m;
  m.resolution(0.05);
  m.data(std::vector<std::uint8_t>(s.begin(), s.end()));
  return m;
}

nav_msgs::msg::Odometry odom(double x, double y) {
  nav_msgs::msg::Odometry o;
  o.pose().pose().position().x(x);
  o.pose().pose().position().y(y);
  o.pose().pose().orientation().w(1.0);
  return o;
}

geometry_msgs::msg::PoseStamped goal(double x, double y) {
  geometry_msgs::msg::PoseStamped g;
  g.pose().position().x(x);
  g.pose().position().y(y);
  return g;
}

}  // namespace

TEST(PlannerComponent, PublishesLatchedReferenceAndFinishes) {
  Harness h;
  h.add("planner", "planner",
        "{mode: trajectory, shape: figure8, speed: 0.5, start_delay: 0.5, finish_margin: 0.2}");
  auto& ref = h.record<peral::msg::Reference>("reference", peral::Qos::latched());
  auto& status = h.record<peral::msg::PlannerStatus>("planner/status");
  h.start();
  h.run_for(20.0);
  ASSERT_EQ(ref.size(), 1u);
  const auto& r = *ref[0].msg;
  EXPECT_EQ(r.name(), "figure8");
  EXPECT_NEAR(peral::from_msg(r.header().stamp()).sec(), ref[0].at.sec() + 0.5,
              1e-9);  // stamp = start time
  ASSERT_GT(r.samples().size(), 100u);
  const double end = peral::from_msg(r.header().stamp()).sec() + r.samples().back().t();
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(status.back().msg->state(), S::FINISHED);
  for (const auto& s : status) {
    if (s.at.sec() < end) {
      EXPECT_NE(s.msg->state(), S::FINISHED) << s.at.sec();
    }
  }
}

TEST(PlannerComponent, OriginFromOdomPlacesTheShapeAtTheRobot) {
  Harness h;
  h.add("planner", "planner",
        "{mode: trajectory, shape: circle, origin_from_odom: true, start_delay: 0}");
  auto& ref = h.record<peral::msg::Reference>("reference", peral::Qos::latched());
  h.start();
  h.run_for(0.5);
  EXPECT_TRUE(ref.empty());  // waits for the robot's pose
  auto o = odom(-2.5, -1.6);
  o.pose().pose().orientation().z(std::sin(M_PI / 4));  // yaw 90 deg
  o.pose().pose().orientation().w(std::cos(M_PI / 4));
  h.inject("odom", o);
  h.run_for(0.5);
  ASSERT_EQ(ref.size(), 1u);
  const auto& s = ref[0].msg->samples();
  EXPECT_NEAR(s.front().x(), -2.5, 1e-9);
  EXPECT_NEAR(s.front().y(), -1.6, 1e-9);
  EXPECT_NEAR(s[10].yaw(), M_PI / 2, 0.02);
}

TEST(PlannerComponent, BadTrajectoryParamsAreConfigErrors) {
  Harness h;
  EXPECT_THROW(h.add("planner", "p1", "{shape: hexagon}"), std::exception);
  EXPECT_THROW(h.add("planner", "p2", "{speed: -1}"), std::exception);
  EXPECT_THROW(h.add("planner", "p3", "{shape: file, file: /nonexistent.csv}"), std::exception);
}

TEST(PlannerComponent, GoalModePlansAroundWallsAndReportsClearStatuses) {
  Harness h;
  h.add("planner", "planner",
        "{mode: goal, plan_rate: 5, unknown_is_obstacle: true}");  // no way round via the unseen
                                                                   // margin
  auto& plan = h.record<nav_msgs::msg::Path>("plan", peral::Qos::latched());
  auto& status = h.record<peral::msg::PlannerStatus>("planner/status");
  h.start();
  h.inject("odom", odom(1.0, 1.0));
  h.inject("goal", goal(5.0, 1.0));
  h.run_for(0.5);
  ASSERT_FALSE(status.empty());
  EXPECT_EQ(status.back().msg->state(), S::PLANNING);  // no map yet: waits, no spin
  h.inject("map/octomap", room_msg(true), peral::Qos::latched());
  h.run_for(0.5);
  ASSERT_FALSE(plan.empty());
  ASSERT_GT(plan.back().msg->poses().size(), 10u);
  EXPECT_EQ(status.back().msg->state(), S::FOLLOWING);
  double max_y = 0;
  for (const auto& p : plan.back().msg->poses()) max_y = std::max(max_y, p.pose().position().y());
  EXPECT_GT(max_y, 3.0);  // through the gap
  // The map changes and blocks the gap: replanned -> unreachable, empty plan.
  h.inject("map/octomap", room_msg(false), peral::Qos::latched());
  h.run_for(0.5);
  EXPECT_EQ(status.back().msg->state(), S::UNREACHABLE) << status.back().msg->text();
  EXPECT_TRUE(plan.back().msg->poses().empty());
  const std::size_t plans_before = plan.size();
  h.run_for(2.0);
  EXPECT_EQ(plan.size(), plans_before);  // no replanning spin without a map change
  h.inject("goal", goal(40.0, 1.0));
  h.run_for(0.5);
  EXPECT_EQ(status.back().msg->state(), S::OUTSIDE_MAP);
  EXPECT_NE(status.back().msg->text().find("outside"), std::string::npos);
  // Reaching: the robot arrives at a reachable goal.
  h.inject("goal", goal(2.0, 2.0));
  h.run_for(0.5);
  EXPECT_EQ(status.back().msg->state(), S::FOLLOWING);
  h.inject("odom", odom(2.05, 2.0));
  h.run_for(0.5);
  EXPECT_EQ(status.back().msg->state(), S::REACHED);
}
