// uuv/stack/mission_sequencer.hpp (with the in-process lockstep loop of stack_loop.hpp where a
// plant is needed).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "stack_loop.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/core/simulation.hpp"
#include "uuv/stack/mission_sequencer.hpp"

using namespace uuv;
using namespace uuv::stack;
using uuv::stack::testing::Loop;

TEST(StackMission, SequencesLegsAndReports) {
  core::VehicleParams v;
  Loop L(v);
  std::vector<MissionLegSpec> legs{{3.0, GoalKind::TimeOptimal, 0, 1.0, 0.05, 20},
                                   {5.0, GoalKind::EnergySaving, 0, 1.0, 0.05, 20},
                                   {4.0, GoalKind::TimedArrival, 9.0, 0.5, 0.05, 20},
                                   {1.0, GoalKind::TimeOptimal, 0, 0.5, 0.05, 20}};
  MissionSequencer m(legs, v.energy);
  std::uint32_t published = 0;
  for (int i = 0; i < 120000 && m.outcome() == MissionSequencer::Outcome::Running; ++i) {
    const StateSample s = L.state();
    if (auto g = m.current_goal(s.stamp_ns); g && g->id != published) {
      published = g->id;
      for (const auto& st : L.gen.on_goal(*g, nullptr)) m.on_status(st);
    }
    L.statuses.clear();
    L.gen.on_state(s, L.statuses);
    for (const auto& st : L.statuses) m.on_status(st);
    L.deliver();
    const auto c = L.ctl.on_state(s);
    if (c.has_reference)
      m.on_setpoint(setpoint_observation(c, s, L.k + 1));  // the controller's observation
    m.on_state(s);
    m.on_command(c.heave_force_n, s.stamp_ns);
    L.x =
        L.plant.step_rk4(static_cast<double>(L.k) * L.dt, L.x, L.plant.clip(c.heave_force_n), L.dt);
    ++L.k;
  }
  ASSERT_EQ(m.outcome(), MissionSequencer::Outcome::Completed) << m.progress();
  for (const auto& r : m.reports()) {
    EXPECT_TRUE(r.done);
    EXPECT_LE(r.max_depth_err_m, 0.05);
    EXPECT_NEAR(r.actual_s, r.planned_s, 0.1 * r.planned_s);
    EXPECT_GT(r.energy_j, 0);
  }
  EXPECT_NEAR(m.reports()[2].planned_s, 9.0, 1e-6);
}

// GIVEN state stamps of their own clock (a realtime simulator, a depth sensor: off the
// generator's 10 ms grid, seeded jitter) that arrive before or after the setpoints bracketing
// them WHEN sequenced THEN every state of the plan is compared with the setpoint for its
// stamp, and the max error is the known offset (an exact-stamp match found none of them).
TEST(StackMission, TrackingErrorAtOffGridStateStamps) {
  for (const bool state_first : {true, false}) {
    core::VehicleParams v;
    MissionSequencer m({{50.0, GoalKind::TimeOptimal, 0, 1.0, 0.05, 20}}, v.energy);
    GoalStatusUpdate acc;
    acc.goal_id = 1;
    acc.state = GoalState::Active;
    acc.plan_start_ns = 1'000'000'000;
    acc.planned_arrival_ns = 60'000'000'000;
    m.on_status(acc);
    const Nanos P = 10'000'000;
    auto sp_at = [&](Nanos t) {  // z_d = 0.3 t^2 (constant acceleration: the Taylor step is exact)
      const double ts = to_s(t - acc.plan_start_ns);
      SetpointSample x;
      x.stamp_ns = t;
      x.goal_id = 1;
      x.sp.depth_m = 0.3 * ts * ts;
      x.sp.velocity_mps = 0.6 * ts;
      x.sp.accel_mps2 = 0.6;
      return x;
    };
    std::mt19937_64 rng(20261215);
    std::uniform_int_distribution<Nanos> jitter(1'000'000, 9'000'000);
    double expect = 0;
    Nanos next_sp = acc.plan_start_ns;
    std::size_t n = 0;
    for (int k = 0; k < 300; ++k) {
      StateSample s;
      s.stamp_ns = acc.plan_start_ns + k * P + jitter(rng);
      const double e = 0.004 * std::sin(0.05 * k);
      expect = std::max(expect, std::fabs(e));
      s.depth_m = sp_at(s.stamp_ns).sp.depth_m + e;
      // the generator answers a state with the setpoints up to its stamp + 2 periods
      auto publish = [&] {
        for (; next_sp <= s.stamp_ns + 2 * P; next_sp += P) m.on_setpoint(sp_at(next_sp));
      };
      if (state_first) {
        m.on_state(s);
        publish();
      } else {
        publish();
        m.on_state(s);
      }
      ++n;
    }
    const auto& r = m.reports()[0];
    EXPECT_EQ(r.states, n) << "state_first " << state_first;
    EXPECT_EQ(r.err_samples, n) << "state_first " << state_first;
    EXPECT_NEAR(r.max_depth_err_m, expect, 1e-9) << "state_first " << state_first;
  }
}

TEST(StackMission, RejectedLegFailsTheMission) {
  core::VehicleParams v;
  MissionSequencer m({{1e9, GoalKind::TimeOptimal, 0, 1, 0.05, 20}}, v.energy);
  TrajectoryGeneratorCore gen(v, {});
  StateSample s{};
  for (const auto& st : gen.on_goal(*m.current_goal(0), &s)) m.on_status(st);
  EXPECT_EQ(m.outcome(), MissionSequencer::Outcome::Failed);
  EXPECT_NE(m.failure().find("rejected"), std::string::npos);
}

// GIVEN commands that arrive before or after the states they answer WHEN interleaved THEN
// the sequencer sees each command after its state and before the next state.
TEST(StackMission, CommandInterleaverOrdersCommandsBetweenTheirStates) {
  core::VehicleParams v;
  std::vector<MissionLegSpec> legs{{3.0, GoalKind::TimeOptimal, 0, 1.0, 0.05, 20}};
  MissionSequencer seq(legs, v.energy, 1);
  CommandInterleaver ci(4);
  auto cmd = [](Nanos answers) {
    ThrustSample t;
    t.state_stamp_ns = answers;
    t.stamp_ns = answers;
    t.heave_force_n = 10.0;
    return t;
  };
  ci.push(cmd(0));
  ci.push(cmd(10));
  ci.before_state(10, seq);  // the answer to state 0 goes before state 10
  EXPECT_EQ(ci.pending(), 1u);
  ci.after_states(10, seq);  // the answer to state 10 after it
  EXPECT_EQ(ci.pending(), 0u);
  for (int i = 0; i < 6; ++i) ci.push(cmd(1000 + i));  // answers to states never seen
  ci.after_states(20, seq);
  EXPECT_EQ(ci.pending(), 4u);  // bounded: the oldest went through
}

TEST(StackMission, LegTableHasOneLinePerLegAndTheTotal) {
  std::vector<MissionLegSpec> legs{{3.0, GoalKind::TimeOptimal, 0, 1.0, 0.05, 20},
                                   {5.0, GoalKind::EnergySaving, 0, 1.0, 0.05, 20}};
  std::vector<LegReport> reps(2);
  reps[0].planned_s = 4.25;
  reps[0].energy_j = 10.0;
  reps[1].energy_j = 2.5;
  const std::string t = format_leg_table(legs, reps);
  EXPECT_NE(t.find("4.25"), std::string::npos);
  EXPECT_NE(t.find("energy-saving"), std::string::npos);
  EXPECT_NE(t.find("total energy 12.5 J"), std::string::npos);
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 4);
}

// Lockstep: a REACHED status that arrives EARLY (the planner's state reader lags behind its
// status reader) ends the leg at the state stamped >= the status, as a prompt reader would;
// without ordering (realtime) it ends at the first state after the hold.
TEST(StackMission, OrderedReachedEndsTheLegAtTheStateOfItsStamp) {
  core::VehicleParams v;
  for (const bool ordered : {false, true}) {
    MissionSequencer m({{1.0, GoalKind::TimeOptimal, 0, 0.5, 0.05, 20}}, v.energy);
    m.order_status_by_stamp(ordered);
    const auto g = m.current_goal(0);
    ASSERT_TRUE(g);
    GoalStatusUpdate acc;
    acc.goal_id = g->id;
    acc.state = GoalState::Accepted;
    acc.planned_arrival_ns = from_s(2.0);
    m.on_status(acc);
    GoalStatusUpdate reached = acc;
    reached.state = GoalState::Reached;
    reached.stamp_ns = from_s(3.0);
    m.on_status(reached);  // before any state: early
    Nanos done_at = -1;
    for (int k = 0; k < 1000 && m.outcome() == MissionSequencer::Outcome::Running; ++k) {
      StateSample s{};
      s.stamp_ns = k * 10'000'000;
      s.step_k = static_cast<std::uint64_t>(k);
      s.depth_m = 1.0;  // at rest on the target from the start
      m.on_state(s);
      if (m.outcome() != MissionSequencer::Outcome::Running) done_at = s.stamp_ns;
    }
    ASSERT_EQ(m.outcome(), MissionSequencer::Outcome::Completed) << m.progress();
    EXPECT_EQ(done_at, ordered ? from_s(3.0) : from_s(0.5)) << "ordered " << ordered;
  }
}
