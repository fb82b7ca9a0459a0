// TimerQueue: due order (ties by creation), limits, re-arming and overrun skipping.
#include <gtest/gtest.h>

#include "timer_queue.hpp"

using peral::host::Timer;
using peral::host::TimerQueue;

namespace {
std::int64_t at(std::int64_t ns) {
  return ns;
}
}  // namespace

TEST(TimerQueue, PopsEarliestFirstAndTiesInCreationOrder) {
  TimerQueue q;
  std::int64_t t20 = at(20), t10 = at(10);
  q.add(
      nullptr, 100, [] {}, &t20);  // seq 0
  q.add(
      nullptr, 100, [] {}, &t10);  // seq 1
  q.add(
      nullptr, 100, [] {}, &t20);  // seq 2
  Timer* a = q.pop_due(1000);
  Timer* b = q.pop_due(1000);
  Timer* c = q.pop_due(1000);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->seq, 1u);
  EXPECT_EQ(b->seq, 0u);
  EXPECT_EQ(c->seq, 2u);
  EXPECT_EQ(q.pop_due(1000), nullptr);
}

TEST(TimerQueue, RespectsLimitAndRearmsOnePeriodLater) {
  TimerQueue q;
  std::int64_t first = 50;
  q.add(
      nullptr, 30, [] {}, &first);
  EXPECT_EQ(q.pop_due(49), nullptr);
  Timer* t = q.pop_due(50);
  ASSERT_NE(t, nullptr);
  q.rearm(t);
  EXPECT_EQ(q.pop_due(79), nullptr);
  t = q.pop_due(80);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->next, 80);
}

TEST(TimerQueue, UnarmedTimersWaitForArmAll) {
  TimerQueue q;
  q.add(
      nullptr, 10, [] {}, nullptr);
  EXPECT_EQ(q.pop_due(1'000'000), nullptr);
  q.arm_all(1000);
  Timer* t = q.pop_due(1010);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->next, 1010);
}

TEST(TimerQueue, FireDueSkipsMissedPeriodsInsteadOfBursting) {
  TimerQueue q;
  std::int64_t first = 100;
  int calls = 0;
  q.add(
      nullptr, 10, [] {}, &first);
  q.fire_due(1000, [&](Timer&) { ++calls; });  // 90 periods late
  EXPECT_EQ(calls, 1);
  Timer* t = q.pop_due(INT64_MAX);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->next, 1010);
}
