// uuv/stack/trajectory_generator.hpp (with the in-process lockstep loop of stack_loop.hpp where a
// plant is needed).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stack_loop.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/core/simulation.hpp"
#include "uuv/stack/trajectory_generator.hpp"

using namespace uuv;
using namespace uuv::stack;
using uuv::stack::testing::Loop;

// GIVEN the lockstep schedule WHEN running the seed's Simulation 3 THEN every sample equals
// uuv_design simulate (core::simulate) to 1e-9.
TEST(StackLockstep, ReproducesCoreSimulation) {
  core::VehicleParams v;
  const auto var = core::PlantVariation::seed(v.model, 0.2, 5.0);
  core::SimulationConfig cfg;
  cfg.target_m = 8;
  cfg.dt_s = 0.001;
  cfg.duration_s = 12;
  cfg.variation = var;
  std::vector<core::SimulationSample> ref;
  core::SimulationSummary sum;
  std::string why;
  ASSERT_TRUE(core::simulate(v, cfg, sum, why, &ref));

  Loop L(v, var);
  Goal g{1, 8.0, GoalKind::TimeOptimal, 0, 0};
  EXPECT_TRUE(L.gen.on_goal(g, nullptr).empty());  // pending until the first state
  double worst = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const StateSample s = L.state();
    worst = std::max({worst, std::fabs(s.depth_m - ref[i].depth_m),
                      std::fabs(s.velocity_mps - ref[i].velocity_mps)});
    const auto c = L.step();
    ASSERT_EQ(c.mode, ControlMode::Tracking) << "k=" << i;
    worst = std::max(worst, std::fabs(c.heave_force_n - ref[i].control.thrust_n));
  }
  EXPECT_LE(worst, 1e-9);
  ASSERT_GE(L.statuses.size(), 3u);
  EXPECT_EQ(L.statuses[0].state, GoalState::Accepted);
  EXPECT_EQ(L.statuses[1].state, GoalState::Active);
  EXPECT_EQ(L.statuses.back().state, GoalState::Reached);
}

TEST(StackGenerator, RestartedGeneratorPicksUpTheGoalMidMotion) {
  core::VehicleParams v;
  Loop L(v);
  const Goal g{1, 8.0, GoalKind::TimeOptimal, 0, 0};
  L.gen.on_goal(g, nullptr);
  for (int i = 0; i < 4000; ++i) L.step();
  const double v_before = L.x.velocity_mps;
  L.gen = TrajectoryGeneratorCore(v, uuv::stack::testing::loop_options(L.period));
  L.delivered_plan_id = 0;
  L.gen.on_goal(g, nullptr);  // transient-local re-delivery
  const auto c = L.step();
  EXPECT_EQ(c.mode, ControlMode::Tracking);
  ASSERT_TRUE(L.gen.has_plan());
  EXPECT_NEAR(L.gen.plan()->evaluate(0).velocity_mps, v_before, 1e-3);  // plan starts moving
  for (int i = 0; i < 12000; ++i) L.step();
  EXPECT_NEAR(L.x.depth_m, 8.0, 0.01);
}

TEST(StackGenerator, StatusLogCountsAndNamesEveryTransition) {
  GoalStatusLog log;
  GoalStatusUpdate u;
  u.goal_id = 7;
  u.target_depth_m = 4.0;
  u.state = GoalState::Accepted;
  EXPECT_NE(log.add(u, 1.5).find("goal 7 accepted: 4 m"), std::string::npos);
  u.state = GoalState::Active;
  EXPECT_EQ(log.add(u, 1.5), "");  // a plain ACTIVE says nothing
  u.reason = "replanned from the current state";
  EXPECT_NE(log.add(u, 1.5).find("replanned"), std::string::npos);
  u.state = GoalState::Rejected;
  u.reason = "depth_m is not a finite number";
  EXPECT_NE(log.add(u, NAN).find("rejected"), std::string::npos);
  EXPECT_EQ(log.accepted, 1u);
  EXPECT_EQ(log.replans, 1u);
  EXPECT_EQ(log.rejected, 1u);
}

namespace {
// The generator fed states that sit `off_m` from its own reference (a vehicle tracking the
// plan, with an estimate `off_m` away), until `until_ns`; returns the last state's stamp.
Nanos track(TrajectoryGeneratorCore& gen, Nanos from_ns, Nanos until_ns, Nanos period, double off_m,
            std::vector<GoalStatusUpdate>& st) {
  Nanos t = from_ns;
  for (; t <= until_ns; t += period) {
    StateSample s;
    s.stamp_ns = t;
    s.seq = static_cast<std::uint64_t>(t / period) + 1;
    if (gen.has_plan()) {
      const core::Setpoint r = gen.reference(t);
      s.depth_m = r.depth_m + off_m;
      s.velocity_mps = r.velocity_mps;
    }
    gen.on_state(s, st);
  }
  return t - period;
}
}  // namespace

// GIVEN a vehicle holding a reached goal (its estimate 3 mm off the reference) WHEN a new
// goal arrives THEN it is planned from the reference, exactly the hold (4 m, at rest),
// starting reference_start_delay after the state it was decided at, and the plan message
// carries the old plan as its first piece (the reference until the new start), so the
// reference is continuous; the plan id counts the decision.
// AND a goal decided 5 cm off the reference (> reference_start_m), or with the option at 0,
// is planned from the measured state at that state's own stamp: one piece.
TEST(StackGenerator, AGoalWhileTrackingStartsFromTheReferenceAfterItsDelay) {
  core::VehicleParams v;
  const Nanos T = 10'000'000;
  for (const double off : {0.003, 0.05}) {
    for (const double ref_m : {0.02, 0.0}) {
      SCOPED_TRACE("offset " + std::to_string(off) + " m, reference_start " +
                   std::to_string(ref_m) + " m");
      TrajectoryGeneratorCore::Options o = uuv::stack::testing::loop_options(T);
      o.reference_start_m = ref_m;
      o.reference_start_delay_ns = 2 * T;
      TrajectoryGeneratorCore gen(v, o);
      std::vector<GoalStatusUpdate> st;
      EXPECT_EQ(gen.plan_id(), 0u);
      gen.on_goal(Goal{1, 4.0, GoalKind::TimeOptimal, 0, 0}, nullptr);
      Nanos t = track(gen, 0, 10 * T, T, 0.0, st);  // the first goal: from the state, at t = 0
      ASSERT_EQ(gen.plan_start_ns(), 0);
      EXPECT_EQ(gen.plan_id(), 1u);
      t = track(gen, t + T, from_s(12.0), T, off, st);  // reached, holding 4 m
      ASSERT_EQ(gen.active_goal(), 1u);
      EXPECT_EQ(gen.plan_id(), 1u);  // holding decides nothing new
      gen.on_goal(Goal{2, 6.0, GoalKind::TimeOptimal, 0, t}, nullptr);
      st.clear();
      t = track(gen, t + T, t + T, T, off, st);  // the state the goal is decided at
      ASSERT_EQ(gen.active_goal(), 2u);
      EXPECT_EQ(gen.plan_id(), 2u);
      ASSERT_GE(st.size(), 2u);
      EXPECT_EQ(st[0].state, GoalState::Accepted);
      const PlanMessage m = gen.plan_message();
      EXPECT_EQ(m.plan_id, 2u);
      EXPECT_EQ(m.decided_at_ns, t);
      const bool from_reference = off <= ref_m;
      if (from_reference) {
        EXPECT_EQ(gen.plan_start_ns(), t + 2 * T);
        EXPECT_EQ(st[0].plan_start_ns, t + 2 * T);
        const core::Setpoint p0 = gen.plan()->evaluate(0);
        EXPECT_DOUBLE_EQ(p0.depth_m, 4.0);  // the hold, not the estimate 4.003
        EXPECT_DOUBLE_EQ(p0.velocity_mps, 0.0);
        ASSERT_EQ(m.piece_count, 2);
        EXPECT_EQ(m.pieces[0].goal_id, 1u);  // the old plan until the new one starts
        EXPECT_EQ(m.pieces[0].start_ns, 0);
        EXPECT_EQ(m.pieces[1].goal_id, 2u);
        EXPECT_EQ(m.pieces[1].start_ns, t + 2 * T);
        EXPECT_DOUBLE_EQ(gen.reference(t + T).depth_m, 4.0);
        EXPECT_GT(gen.reference(t + 2 * T).accel_mps2,
                  0.5);  // the time-optimal start: full thrust down
      } else {
        EXPECT_EQ(gen.plan_start_ns(), t);
        EXPECT_NEAR(gen.plan()->evaluate(0).depth_m, 4.0 + off, 1e-12);  // from the estimate
        ASSERT_EQ(m.piece_count, 1);
        EXPECT_EQ(m.pieces[0].goal_id, 2u);
        EXPECT_EQ(m.pieces[0].start_ns, t);
      }
      // Either way the goal is flown: reached, then holding 6 m.
      const Nanos end = track(gen, t + T, t + from_s(10.0), T, 0.0, st);
      EXPECT_EQ(st.back().state, GoalState::Reached);
      EXPECT_NEAR(gen.reference(end).depth_m, 6.0, 1e-9);
    }
  }
}

// GIVEN lockstep delays (every decision starts L after its state) WHEN the generator has
// processed state t THEN its watermark is t + L, and no plan it decides later starts at or
// before that watermark.
TEST(StackGenerator, TheWatermarkBoundsEveryLaterDecision) {
  core::VehicleParams v;
  const Nanos T = 10'000'000;
  TrajectoryGeneratorCore::Options o = uuv::stack::testing::loop_options(T);
  o.reference_start_delay_ns = 10 * T;
  o.state_start_delay_ns = 10 * T;
  TrajectoryGeneratorCore gen(v, o);
  std::vector<GoalStatusUpdate> st;
  Nanos watermark = -1;
  std::uint32_t seen = 0;
  gen.on_goal(Goal{1, 4.0, GoalKind::TimeOptimal, 0, 0}, nullptr);
  for (Nanos t = 0; t <= from_s(30.0); t += T) {
    if (t == from_s(8.0)) gen.on_goal(Goal{2, 2.0, GoalKind::TimeOptimal, 0, t}, nullptr);
    if (t == from_s(8.05)) gen.on_goal(Goal{3, 7.0, GoalKind::EnergySaving, 0, t}, nullptr);
    StateSample s;
    s.stamp_ns = t;
    s.seq = static_cast<std::uint64_t>(t / T) + 1;
    // A vehicle that falls 0.5 m behind at 20 s: a replan from the state.
    const double lag = t >= from_s(20.0) && t < from_s(20.02) ? 0.5 : 0.0;
    s.depth_m = gen.has_plan() ? gen.reference(t).depth_m + lag : 0.0;
    gen.on_state(s, st);
    if (gen.plan_id() != seen) {
      seen = gen.plan_id();
      EXPECT_GT(gen.plan_message().newest().start_ns, watermark)
          << "decision " << seen << " at t = " << to_s(t);
      EXPECT_EQ(gen.plan_message().newest().start_ns, t + 10 * T);
    }
    watermark = gen.decided_through(t);
    EXPECT_EQ(watermark, t + 10 * T);
  }
  EXPECT_GE(seen, 4u);  // goals 1, 2, 3 and the replan
}
