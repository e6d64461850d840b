// uuv/stack/goal_schedule.hpp
#include <gtest/gtest.h>

#include "uuv/stack/goal_schedule.hpp"

using namespace uuv::stack;

namespace {
Goal goal(std::uint32_t id, Nanos stamp) {
  return Goal{id, 5.0, GoalKind::TimeOptimal, 0, stamp, id};
}
}  // namespace

TEST(GoalSchedule, RealtimePassesEveryGoalAtOnce) {
  GoalSchedule s(0);
  EXPECT_TRUE(s.push(goal(1, 123), Nanos{1000}));
  ASSERT_TRUE(s.pop_immediate());
  EXPECT_FALSE(s.pop_immediate());
}

// GIVEN a goal decided at t = 1.00 s and a 0.5 s delay WHEN it arrives at any state before
// 1.50 s THEN it takes effect exactly at the state of 1.50 s (the same in every run).
TEST(GoalSchedule, LockstepGoalTakesEffectAtItsStampPlusTheDelay) {
  for (Nanos arrival : {Nanos{1'000'000'000}, Nanos{1'200'000'000}, Nanos{1'490'000'000}}) {
    GoalSchedule s(500'000'000);
    EXPECT_TRUE(s.push(goal(2, 1'000'000'000), arrival));
    EXPECT_FALSE(s.pop_immediate());
    EXPECT_FALSE(s.pop_due(1'490'000'000));
    const auto g = s.pop_due(1'500'000'000);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->id, 2u);
    EXPECT_EQ(s.late(), 0u);
  }
}

TEST(GoalSchedule, FirstGoalAtOnceAndALateGoalIsCounted) {
  GoalSchedule s(500'000'000);
  EXPECT_TRUE(s.push(goal(1, 0), std::nullopt));  // decided before any state
  EXPECT_TRUE(s.pop_immediate());
  EXPECT_FALSE(
      s.push(goal(2, 1'000'000'000), Nanos{1'600'000'000}));  // generator already past 1.5 s
  EXPECT_EQ(s.late(), 1u);
  EXPECT_TRUE(s.pop_due(1'610'000'000));  // the next state
}

// GIVEN a deferred goal WHEN the generator has already published `ahead` past its start THEN
// it is late; otherwise next_due() tells where the current plan's setpoints must stop.
TEST(GoalSchedule, NextDueBoundsTheOldPlanAndAheadMakesAGoalLate) {
  GoalSchedule s(from_s(1.0));
  Goal g;
  g.id = 7;
  g.stamp_ns = from_s(2.0);
  EXPECT_FALSE(s.next_due());
  EXPECT_TRUE(s.push(g, from_s(2.5), from_s(0.06)));  // published up to 2.56 s < 3.0 s
  ASSERT_TRUE(s.next_due());
  EXPECT_EQ(*s.next_due(), from_s(3.0));
  Goal h = g;
  h.id = 8;
  EXPECT_FALSE(s.push(h, from_s(2.95), from_s(0.06)));  // 3.01 s >= 3.0 s: the old plan reached it
  EXPECT_EQ(s.late(), 1u);
}
