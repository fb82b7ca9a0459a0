// Goal mode's decisions (GoalNavigator): statuses in order, when it replans, and that a failed
// plan is reported as a failure (not followed by an "ok" report).
#include <gtest/gtest.h>

#include <cmath>

#include "peral/planner/goal_navigator.hpp"

using namespace peral::planner;

namespace {

/// 5 x 3 m free grid at 0.05 m; `wall`: a lethal wall across x = 2.5 m (full height: no way round).
Costmap grid(bool wall) {
  Costmap m(0.0, 0.0, 100, 60, 0.05);
  for (int j = 0; j < 60; ++j)
    for (int i = 0; i < 100; ++i)
      m.set(i, j, wall && (i == 50 || i == 51) ? Costmap::Cell::Lethal : Costmap::Cell::Free);
  m.inflate(0.15, 0.3, 1.0, 0.0, false);
  return m;
}

}  // namespace

TEST(GoalNavigator, ReportsWhatItWaitsForThenFollowsAPath) {
  GoalNavigator nav;
  EXPECT_EQ(nav.step(0.0).state, GoalState::Idle);
  ASSERT_TRUE(nav.set_goal({4.0, 1.5}));
  EXPECT_EQ(nav.step(0.5).text, "waiting for odom");
  nav.set_pose({0.5, 1.5});
  EXPECT_EQ(nav.step(1.0).text, "waiting for map/octomap");
  nav.set_costmap(grid(false));
  const GoalStep s = nav.step(1.5);
  ASSERT_TRUE(s.planned);
  EXPECT_EQ(s.state, GoalState::Following);
  EXPECT_FALSE(s.failed);
  ASSERT_TRUE(s.publish_path);
  ASSERT_GE(s.path.size(), 2u);
  EXPECT_NEAR(s.path.back().x, 4.0, 0.06);
  // Nothing changed: no new plan, same status.
  const GoalStep again = nav.step(2.0);
  EXPECT_FALSE(again.planned);
  EXPECT_FALSE(again.publish_path);
  EXPECT_EQ(again.state, GoalState::Following);
  EXPECT_EQ(nav.plans(), 1u);
}

TEST(GoalNavigator, ReplansAtMostEveryPeriodOnMapChangesAndAtOnceWhenBlocked) {
  GoalNavigator nav({.goal_tolerance = 0.15, .replan_period = 3.0});
  nav.set_goal({4.0, 1.5});
  nav.set_pose({0.5, 1.5});
  nav.set_costmap(grid(false));
  ASSERT_TRUE(nav.step(10.0).planned);
  nav.set_costmap(grid(false));  // a new, unchanged map 1 s later: not yet
  EXPECT_FALSE(nav.step(11.0).planned);
  nav.set_costmap(grid(false));  // 3 s after the plan: periodic replan
  EXPECT_TRUE(nav.step(13.0).planned);
  nav.set_costmap(grid(true));  // 0.5 s later the path is cut: replan now, and fail
  const GoalStep s = nav.step(13.5);
  ASSERT_TRUE(s.planned);
  EXPECT_TRUE(s.failed);
  EXPECT_EQ(s.state, GoalState::Unreachable);
  EXPECT_TRUE(s.publish_path);
  EXPECT_TRUE(s.path.empty());
}

TEST(GoalNavigator, AfterAFailureOnlyANewMapOrGoalRetries) {
  GoalNavigator nav;
  nav.set_goal({4.0, 1.5});
  nav.set_pose({0.5, 1.5});
  nav.set_costmap(grid(true));
  const GoalStep failed = nav.step(1.0);
  ASSERT_TRUE(failed.failed);
  for (double t = 1.5; t < 10.0; t += 0.5) {
    const GoalStep s = nav.step(t);
    EXPECT_FALSE(s.planned) << t;
    EXPECT_EQ(s.state, GoalState::Unreachable) << t;
  }
  nav.set_costmap(grid(false));  // the wall is gone
  const GoalStep ok = nav.step(10.0);
  ASSERT_TRUE(ok.planned);
  EXPECT_EQ(ok.state, GoalState::Following);
  EXPECT_EQ(nav.plans(), 2u);
}

TEST(GoalNavigator, ReachedClearsThePathAndNonFiniteGoalsAreRefused) {
  GoalNavigator nav;
  nav.set_goal({1.0, 1.0});
  nav.set_pose({0.5, 1.0});
  nav.set_costmap(grid(false));
  ASSERT_EQ(nav.step(1.0).state, GoalState::Following);
  EXPECT_FALSE(nav.set_goal({std::nan(""), 1.0}));  // refused: the old goal stays
  EXPECT_DOUBLE_EQ(nav.goal().x, 1.0);
  nav.set_pose({0.95, 1.02});
  const GoalStep r = nav.step(2.0);
  EXPECT_EQ(r.state, GoalState::Reached);
  EXPECT_TRUE(r.publish_path);
  EXPECT_TRUE(r.path.empty());
  EXPECT_FALSE(nav.step(3.0).publish_path);
  EXPECT_EQ(nav.step(3.0).state, GoalState::Reached);
}
