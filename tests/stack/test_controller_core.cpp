// uuv/stack/controller_core.hpp and uuv/stack/plan.hpp (with the in-process lockstep loop of
// stack_loop.hpp where a plant is needed).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "stack_loop.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/core/simulation.hpp"
#include "uuv/stack/controller_core.hpp"

using namespace uuv;
using namespace uuv::stack;
using uuv::stack::testing::Loop;

namespace {
PlanMessage one_plan(const core::VehicleParams& v, std::uint32_t plan_id, Nanos decided_at,
                     Nanos start, double from_m, double to_m, std::uint32_t goal_id) {
  PlanMessage m;
  m.plan_id = plan_id;
  m.decided_at_ns = decided_at;
  m.piece_count = 1;
  m.pieces[0].start_ns = start;
  m.pieces[0].goal_id = goal_id;
  EXPECT_EQ(core::DepthPlan::compute(v.model, v.time_optimal, v.trajectory, {0.0, from_m, 0.0},
                                     to_m, m.pieces[0].plan),
            core::PlanError::Ok);
  return m;
}
StateSample at(Nanos t, double z = 0, double dz = 0) {
  StateSample s;
  s.stamp_ns = t;
  s.depth_m = z;
  s.velocity_mps = dz;
  return s;
}
}  // namespace

// GIVEN a descent in progress WHEN the generator is lost THEN the controller flies the active
// plan to its end (HOLD) and holds 8 m; WHEN it is back THEN TRACKING again.
TEST(StackFailsafe, GeneratorLostFliesTheActivePlanToItsEndAndHolds) {
  core::VehicleParams v;
  Loop L(v);
  L.gen.on_goal(Goal{1, 8.0, GoalKind::TimeOptimal, 0, 0}, nullptr);
  for (int i = 0; i < 3000; ++i) L.step();  // mid-descent
  L.drop_plans = true;
  L.ctl.set_generator_lost(true);
  ControllerCore::Command c = L.step();
  EXPECT_EQ(c.mode, ControlMode::Hold);
  for (int i = 0; i < 12000; ++i) c = L.step();
  EXPECT_EQ(c.mode, ControlMode::Hold);
  EXPECT_DOUBLE_EQ(c.desired.depth_m, 8.0);
  EXPECT_NEAR(L.x.depth_m, 8.0, 0.005);
  EXPECT_NEAR(L.x.velocity_mps, 0.0, 0.005);
  L.drop_plans = false;
  L.ctl.set_generator_lost(false);
  c = L.step();
  EXPECT_EQ(c.mode, ControlMode::Tracking);
}

TEST(StackFailsafe, GeneratorLossCanBeConfiguredToSurface) {
  core::VehicleParams v;
  ControllerCore c(v, ControllerCore::GeneratorLoss::Surface);
  c.on_plan(one_plan(v, 1, 0, 0, 5.0, 8.0, 1));
  EXPECT_EQ(c.on_state(at(0, 5.0)).mode, ControlMode::Tracking);
  c.set_generator_lost(true);
  const auto k = c.on_state(at(100'000'000, 5.0));
  EXPECT_EQ(k.mode, ControlMode::FailsafeNoSetpoint);
  EXPECT_EQ(k.heave_force_n, 0.0);
  EXPECT_FALSE(k.has_reference);
}

TEST(StackFailsafe, NoStateGivesNeutralAndIdleBeforeAPlan) {
  core::VehicleParams v;
  ControllerCore c(v);
  EXPECT_EQ(c.on_state(StateSample{}).mode, ControlMode::Idle);
  EXPECT_EQ(c.on_state(StateSample{}).heave_force_n, 0.0);
  EXPECT_FALSE(c.on_state(StateSample{}).has_reference);
  const auto t = c.on_state_timeout();
  EXPECT_EQ(t.mode, ControlMode::FailsafeNoState);
  EXPECT_EQ(t.heave_force_n, 0.0);
}

// GIVEN a plan P1 and a later decision P2 that starts in the future WHEN states come before
// and after P2's start THEN each is answered with the piece that is the reference at its own
// stamp, bit-identical to evaluating that plan; a re-delivery of P1 changes nothing.
TEST(ControllerCore, EachStateGetsThePieceThatIsTheReferenceAtItsStamp) {
  core::VehicleParams v;
  ControllerCore c(v);
  const PlanMessage p1 = one_plan(v, 1, 0, 0, 0.0, 4.0, 1);
  PlanMessage p2 = one_plan(v, 2, from_s(10.0), from_s(10.5), 4.0, 6.0, 2);
  EXPECT_TRUE(c.on_plan(p1));
  EXPECT_TRUE(c.on_plan(p2));
  EXPECT_FALSE(c.on_plan(p1));  // an older decision again: ignored
  const auto before = c.on_state(at(from_s(10.49)));
  EXPECT_EQ(before.goal_id, 1u);
  const core::Setpoint r1 = p1.pieces[0].plan.evaluate(to_s(from_s(10.49)));
  EXPECT_EQ(before.desired.depth_m, r1.depth_m);
  EXPECT_EQ(before.desired.thrust_n, r1.thrust_n);
  const auto after = c.on_state(at(from_s(10.6), 4.0));
  EXPECT_EQ(after.goal_id, 2u);
  const core::Setpoint r2 = p2.pieces[0].plan.evaluate(to_s(from_s(10.6) - from_s(10.5)));
  EXPECT_EQ(after.desired.depth_m, r2.depth_m);
  EXPECT_EQ(after.desired.velocity_mps, r2.velocity_mps);
  EXPECT_EQ(after.desired.accel_mps2, r2.accel_mps2);
  EXPECT_EQ(after.desired.thrust_n, r2.thrust_n);
}

// GIVEN a controller that starts late WHEN it receives only a decision whose new plan has not
// started THEN the message's first piece (the plan that is the reference until then) answers
// the states before the start; with no such piece it holds the start depth at u = N.
TEST(ControllerCore, ALateControllerUsesThePieceThePlanContinues) {
  core::VehicleParams v;
  const PlanMessage p1 = one_plan(v, 1, 0, 0, 0.0, 4.0, 1);
  PlanMessage two = one_plan(v, 2, from_s(10.0), from_s(10.5), 4.0, 6.0, 2);
  two.pieces[1] = two.pieces[0];
  two.pieces[0] = p1.pieces[0];
  two.piece_count = 2;
  ControllerCore late(v);
  late.on_plan(two);
  EXPECT_EQ(late.on_state(at(from_s(10.2), 4.0)).goal_id, 1u);
  EXPECT_EQ(late.on_state(at(from_s(10.6), 4.0)).goal_id, 2u);
  ControllerCore future_only(v);
  future_only.on_plan(one_plan(v, 1, 0, from_s(1.0), 2.0, 6.0, 7));
  const auto hold = future_only.on_state(at(from_s(0.5), 2.0));
  EXPECT_EQ(hold.mode, ControlMode::Tracking);
  EXPECT_EQ(hold.desired.depth_m, 2.0);
  EXPECT_EQ(hold.desired.velocity_mps, 0.0);
  EXPECT_EQ(hold.desired.thrust_n, v.model.N_n);
}

// GIVEN a restarted generator (plan ids from 1 again) WHEN its first decision arrives THEN it
// is taken: it was decided at a later state than the controller's last one.
TEST(ControllerCore, ARestartedGeneratorsDecisionsAreTaken) {
  core::VehicleParams v;
  ControllerCore c(v);
  c.on_plan(one_plan(v, 5, from_s(1.0), from_s(1.0), 0.0, 4.0, 1));
  EXPECT_TRUE(c.on_plan(one_plan(v, 1, from_s(9.0), from_s(9.0), 4.0, 2.0, 2)));
  EXPECT_EQ(c.on_state(at(from_s(9.5), 4.0)).goal_id, 2u);
}

// GIVEN lockstep watermarks WHEN a state's stamp is past the latest one THEN it is not decided
// yet; a lost generator decides nothing more, so every state is then answerable.
TEST(ControllerCore, DecidedThroughFollowsTheWatermark) {
  core::VehicleParams v;
  ControllerCore c(v);
  EXPECT_FALSE(c.decided_through(0));
  PlanMessage p = one_plan(v, 1, 0, 100'000'000, 0.0, 4.0, 1);
  p.final_through_ns = 100'000'000;
  c.on_plan(p);
  EXPECT_TRUE(c.decided_through(100'000'000));
  EXPECT_FALSE(c.decided_through(110'000'000));
  p.final_through_ns = 150'000'000;  // the same decision, the watermark moved
  EXPECT_FALSE(c.on_plan(p));
  EXPECT_TRUE(c.decided_through(150'000'000));
  c.set_generator_lost(true);
  EXPECT_TRUE(c.decided_through(from_s(1e6)));
}

// Seeded property: whatever the order in which decisions that each start later arrive, and
// whatever is pruned, the reference at t equals the plan of the latest decision starting at
// or before t (bit for bit).
TEST(ControllerCore, TheReferenceIsTheLatestStartedDecisionProperty) {
  core::VehicleParams v;
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> depth(0.0, 20.0);
  for (int trial = 0; trial < 200; ++trial) {
    ControllerCore c(v);
    std::vector<PlanMessage> sent;
    Nanos t = 0;
    double z = depth(rng);
    for (std::uint32_t id = 1; id <= 6; ++id) {
      const Nanos decided = t;
      const Nanos start = decided + static_cast<Nanos>(rng() % 5) * 10'000'000;
      const double to = depth(rng);
      sent.push_back(one_plan(v, id, decided, start, z, to, id));
      c.on_plan(sent.back());
      z = to;
      t = start + static_cast<Nanos>(1 + rng() % 300) * 10'000'000;
      const Nanos probe = decided + static_cast<Nanos>(rng() % 400) * 10'000'000;
      if (probe < sent.back().pieces[0].start_ns)
        continue;  // only after the newest start: prune-safe
      const auto cmd = c.on_state(at(probe, z));
      const PlanPiece& expect = sent.back().pieces[0];
      const core::Setpoint r = expect.evaluate(probe);
      ASSERT_EQ(cmd.goal_id, expect.goal_id) << "trial " << trial;
      ASSERT_EQ(cmd.desired.depth_m, r.depth_m);
      ASSERT_EQ(cmd.desired.thrust_n, r.thrust_n);
    }
  }
}
