// uuv/stack/goal.hpp (with the in-process lockstep loop of stack_loop.hpp where a plant is needed).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stack_loop.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/core/simulation.hpp"
#include "uuv/stack/goal.hpp"

using namespace uuv;
using namespace uuv::stack;
using uuv::stack::testing::Loop;

TEST(StackGoals, BadGoalsAreRejectedWithReasonAndBehaviourKept) {
  core::VehicleParams v;
  v.max_depth_m = 50;
  Loop L(v);
  ASSERT_TRUE(L.gen.on_goal(Goal{1, 5.0, GoalKind::TimeOptimal, 0, 0}, nullptr).empty());
  for (int i = 0; i < 100; ++i) L.step();
  const StateSample s = L.state();
  struct Bad {
    Goal g;
    const char* needle;
  };
  const Bad bad[] = {
      {{2, NAN, GoalKind::TimeOptimal, 0, 0}, "finite"},
      {{3, INFINITY, GoalKind::TimeOptimal, 0, 0}, "finite"},
      {{4, -1.0, GoalKind::TimeOptimal, 0, 0}, "negative"},
      {{5, 80.0, GoalKind::EnergySaving, 0, 0}, "maximum depth"},
      {{6, 10.0, GoalKind::TimedArrival, 0.5, 0}, "infeasible"},
      {{7, 10.0, GoalKind::TimedArrival, NAN, 0}, "arrival_time_s"},
  };
  for (const auto& b : bad) {
    const auto st = L.gen.on_goal(b.g, &s);
    ASSERT_EQ(st.size(), 1u) << b.needle;
    EXPECT_EQ(st[0].state, GoalState::Rejected);
    EXPECT_NE(st[0].reason.find(b.needle), std::string::npos) << st[0].reason;
    EXPECT_EQ(L.gen.active_goal(), 1u);  // the vehicle keeps its current behaviour
  }
  for (int i = 0; i < 8000; ++i) L.step();
  EXPECT_NEAR(L.x.depth_m, 5.0, 0.01);
}

TEST(StackGoals, TimedArrivalArrivesOnTime) {
  core::VehicleParams v;
  Loop L(v);
  L.gen.on_goal(Goal{1, 6.0, GoalKind::TimedArrival, 12.0, 0}, nullptr);
  L.step();
  ASSERT_TRUE(L.gen.has_plan());
  EXPECT_NEAR(L.gen.plan()->end_time(), 12.0, 1e-9);
}
