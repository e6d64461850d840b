// uuv::vehicle::ThrusterContract on the MockBackend: lifecycle, arm delay, watchdog, the one
// clamp, allocation, non-finite commands, status schedule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "uuv/vehicle/sim_vehicle.hpp"
#include "uuv/vehicle/thruster_contract.hpp"

namespace uuv::vehicle {
namespace {

constexpr Nanos kMs = 1'000'000;

ContractParams armed_params(Nanos arm_delay_ns = 100 * kMs) {
  ContractParams p;
  p.limit_low_n = -100;
  p.limit_high_n = 100;
  p.arm = true;
  p.arm_delay_ns = arm_delay_ns;
  p.watchdog_ns = 25 * kMs;
  return p;
}

TEST(ThrusterContract, DisarmedNeverAppliesThrust) {
  // GIVEN a contract built without arming
  MockBackend mock;
  ContractParams p = armed_params();
  p.arm = false;
  ThrusterContract c(p, mock);
  c.start(0);
  // WHEN commands flow for 10 s of ticks
  for (Nanos t = 0; t < 10'000 * kMs; t += 10 * kMs) {
    c.on_command(50.0, 1, t);
    c.update(t);
    // THEN the output stays neutral, disarmed
    ASSERT_EQ(mock.last().mode, Lifecycle::kDisarmed);
    ASSERT_TRUE(mock.last().neutral);
    ASSERT_EQ(mock.heave_force_n(), 0.0);
  }
  EXPECT_FALSE(mock.ever_thrust());
  EXPECT_EQ(c.counters().commands, 1000u);
  EXPECT_EQ(c.status().commanded_heave_force_n, 50.0);
  EXPECT_FALSE(c.status().armed);
}

TEST(ThrusterContract, ArmingIsNeutralUntilTheDelayEnds) {
  // GIVEN an armed contract with a 100 ms arm delay, a command already there at start
  MockBackend mock;
  ThrusterContract c(armed_params(100 * kMs), mock);
  c.start(0);
  Nanos t = 0;
  for (; t < 100 * kMs; t += kMs) {
    c.on_command(30.0, static_cast<std::uint64_t>(t / kMs) + 1, t);
    c.update(t);
    // THEN every tick before the delay ends is neutral (arming), not armed
    ASSERT_EQ(mock.last().mode, Lifecycle::kArming) << t;
    ASSERT_EQ(mock.heave_force_n(), 0.0);
    ASSERT_FALSE(mock.last().armed);
  }
  EXPECT_FALSE(mock.ever_thrust());
  // WHEN the delay ends with a fresh command
  c.on_command(30.0, 101, t);
  c.update(t);
  // THEN it is armed and active at once
  EXPECT_EQ(c.event(), Event::kArmed);
  EXPECT_TRUE(mock.last().armed);
  EXPECT_EQ(mock.last().mode, Lifecycle::kActive);
  EXPECT_EQ(mock.heave_force_n(), 30.0);
  EXPECT_EQ(mock.last().command_seq, 101u);
}

TEST(ThrusterContract, ArmedWithoutCommandIsNeutral) {
  MockBackend mock;
  ThrusterContract c(armed_params(0), mock);
  c.start(0);
  c.update(0);
  EXPECT_EQ(c.event(), Event::kArmed);
  EXPECT_EQ(mock.last().mode, Lifecycle::kNeutral);
  EXPECT_TRUE(mock.last().armed);
  EXPECT_EQ(mock.last().command_seq, 0u);
  c.on_command(-20.0, 7, 5 * kMs);
  c.update(10 * kMs);
  EXPECT_EQ(c.event(), Event::kFirstActive);
  EXPECT_EQ(mock.heave_force_n(), -20.0);
}

TEST(ThrusterContract, WatchdogGoesNeutralAndBack) {
  // GIVEN an active contract (watchdog 25 ms)
  MockBackend mock;
  ThrusterContract c(armed_params(0), mock);
  c.start(0);
  c.on_command(40.0, 1, 0);
  c.update(0);
  ASSERT_EQ(mock.last().mode, Lifecycle::kActive);
  // WHEN no command comes for exactly the timeout: still active (age <= timeout)
  c.update(25 * kMs);
  EXPECT_EQ(mock.last().mode, Lifecycle::kActive);
  // THEN one nanosecond later: neutral, a neutral event, 0 N, command_seq kept
  c.update(25 * kMs + 1);
  EXPECT_EQ(c.event(), Event::kLost);
  EXPECT_EQ(mock.last().mode, Lifecycle::kNeutral);
  EXPECT_EQ(mock.heave_force_n(), 0.0);
  EXPECT_EQ(mock.last().command_seq, 1u);
  EXPECT_EQ(c.counters().neutral_events, 1u);
  // WHEN commands come back: active again, no second neutral event
  c.on_command(41.0, 2, 30 * kMs);
  c.update(30 * kMs);
  EXPECT_EQ(c.event(), Event::kResumed);
  EXPECT_EQ(mock.heave_force_n(), 41.0);
  EXPECT_EQ(c.counters().neutral_events, 1u);
}

TEST(ThrusterContract, OneClampAtTheVehicleLimits) {
  MockBackend mock;
  ThrusterContract c(armed_params(0), mock);
  c.start(0);
  Nanos t = 0;
  for (const double u : {250.0, -1e9, 99.999, -100.0, 100.0, 0.0}) {
    t += kMs;
    c.on_command(u, 1, t);
    c.update(t);
    EXPECT_EQ(mock.heave_force_n(), std::clamp(u, -100.0, 100.0)) << u;
    EXPECT_EQ(mock.last().saturated, u != std::clamp(u, -100.0, 100.0)) << u;
    EXPECT_EQ(mock.last().commanded_heave_force_n, u);
  }
  EXPECT_EQ(c.counters().saturated_ticks, 2u);
}

TEST(ThrusterContract, ClampThenAllocationSaturation) {
  // GIVEN two vertical thrusters that can push down 2 x 30 N = 60 N in all
  ContractParams p = armed_params(0);
  p.thrusters = {{"port", 0, +1, 1.0, -20, 30}, {"stbd", 1, -1, 1.0, -30, 20}};
  MockBackend mock;
  ThrusterContract c(p, mock);
  c.start(0);
  // WHEN 80 N is commanded (inside the vehicle limits)
  c.on_command(80.0, 3, 0);
  c.update(0);
  // THEN the allocation scales both alike: applied = the achieved heave, saturated
  EXPECT_TRUE(mock.last().saturated);
  EXPECT_EQ(mock.last().thrusters, 2u);
  EXPECT_NEAR(mock.heave_force_n(), 60.0, 1e-12);  // s = 30 / 40 on both
  EXPECT_NEAR(mock.last().thrust_n[0], 30.0, 1e-12);
  EXPECT_NEAR(mock.last().thrust_n[1], -30.0, 1e-12);  // direction -1: own force reversed
  // WHEN neutral (watchdog): every thruster at 0 N
  c.update(kMs * 1000);
  EXPECT_TRUE(mock.last().neutral);
  EXPECT_EQ(mock.last().thrust_n[0], 0.0);
  EXPECT_EQ(mock.last().thrust_n[1], 0.0);
  EXPECT_EQ(mock.heave_force_n(), 0.0);
}

TEST(ThrusterContract, NonFiniteCommandIsNeutral) {
  MockBackend mock;
  ThrusterContract c(armed_params(0), mock);
  c.start(0);
  c.on_command(10.0, 1, 0);
  c.update(0);
  ASSERT_EQ(mock.heave_force_n(), 10.0);
  for (const double bad : {NAN, INFINITY, -INFINITY}) {
    c.on_command(bad, 2, kMs);
    c.update(kMs);
    EXPECT_EQ(mock.last().mode, Lifecycle::kNeutral);
    EXPECT_EQ(mock.heave_force_n(), 0.0);
    EXPECT_TRUE(std::isfinite(mock.heave_force_n()));
    EXPECT_EQ(mock.last().command_seq, 1u) << "a non-finite command is never applied";
  }
  EXPECT_EQ(c.counters().nonfinite_commands, 3u);
  EXPECT_EQ(c.counters().neutral_events, 0u) << "not a lost stream";
  c.on_command(5.0, 3, 2 * kMs);
  c.update(2 * kMs);
  EXPECT_EQ(mock.heave_force_n(), 5.0);
}

TEST(ThrusterContract, RandomCommandsNeverExceedLimitsNorThrustBeforeArming) {
  // Seeded property: whatever arrives (any value, any timing), the applied force is finite,
  // within the limits, and 0 N before the arm delay ends.
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> force(-1e3, 1e3), pick(0, 1);
  for (int run = 0; run < 50; ++run) {
    MockBackend mock;
    const Nanos delay = static_cast<Nanos>(pick(rng) * 500) * kMs;
    ThrusterContract c(armed_params(delay), mock);
    const Nanos t0 = static_cast<Nanos>(pick(rng) * 1e12);
    c.start(t0);
    for (int i = 0; i < 2000; ++i) {
      const Nanos t = t0 + i * 5 * kMs;
      if (pick(rng) < 0.7) {
        const double r = pick(rng);
        c.on_command(r < 0.05 ? NAN : r < 0.07 ? INFINITY : force(rng), i, t);
      }
      const ThrusterOutput& o = c.update(t);
      ASSERT_TRUE(std::isfinite(o.applied_heave_force_n));
      ASSERT_GE(o.applied_heave_force_n, -100.0);
      ASSERT_LE(o.applied_heave_force_n, 100.0);
      if (t - t0 < delay) {
        ASSERT_EQ(o.applied_heave_force_n, 0.0);
      }
      ASSERT_EQ(o.neutral, o.mode != Lifecycle::kActive);
    }
  }
}

TEST(ThrusterContract, RejectsBadParams) {
  MockBackend mock;
  ContractParams p = armed_params();
  p.watchdog_ns = 0;
  EXPECT_THROW(ThrusterContract(p, mock), std::invalid_argument);
  p = armed_params();
  p.arm_delay_ns = -1;
  EXPECT_NE(p.validate(), "");
  p = armed_params();
  p.limit_low_n = NAN;
  EXPECT_NE(p.validate(), "");
}

TEST(StatusSchedule, PeriodicAndOnChange) {
  StatusSchedule s(100 * kMs);
  ThrusterStatus st;
  EXPECT_TRUE(s.due(st, 0));  // first
  EXPECT_FALSE(s.due(st, 50 * kMs));
  st.armed = true;
  EXPECT_TRUE(s.due(st, 60 * kMs));  // change
  EXPECT_FALSE(s.due(st, 99 * kMs));
  EXPECT_TRUE(s.due(st, 100 * kMs));  // grid
  EXPECT_FALSE(s.due(st, 150 * kMs));
  EXPECT_TRUE(s.due(st, 1000 * kMs));  // after a stall: resync
  EXPECT_FALSE(s.due(st, 1050 * kMs));
  EXPECT_TRUE(s.due(st, 1100 * kMs));
}

}  // namespace
}  // namespace uuv::vehicle

namespace uuv::vehicle {
namespace {

TEST(SimVehicle, DoesNotMoveBeforeTheArmDelayEnds) {
  // GIVEN the simulated vehicle at the surface equilibrium, armed after 0.5 s (simulated)
  core::VehicleParams v;
  core::SurfaceParams surf{0.2, 200.124, 0.5};
  const double z_float = surf.float_depth_m(v.model.N_n);
  PlantOptions po;
  po.start_depth_m = z_float;
  ContractParams cp = armed_params(500 * kMs);
  cp.watchdog_ns = 25 * kMs;
  SimVehicle sim(make_plant(v, std::nullopt, surf, po, [](const std::string&) {}), cp, v, 10 * kMs,
                 0.01);
  sim.thrust().start(0);
  // WHEN the controller asks for 58 N on every step for 2 s
  for (int k = 0; k < 200; ++k) {
    const Nanos t = sim.stamp(sim.k());
    stack::ThrustSample c;
    c.stamp_ns = t;
    c.seq = static_cast<std::uint64_t>(k) + 1;
    c.heave_force_n = 58.0;
    ASSERT_TRUE(sim.thrust().offer(c, {}, t, t).ok);
    const SimVehicle::Tick& r = sim.tick(t, t);
    // THEN no state before step 50 moved; from step 51 on the vehicle dives
    if (k <= 50) {
      ASSERT_NEAR(sim.state().depth_m, z_float, 1e-12) << k;
      ASSERT_EQ(r.heave_force_n, k < 50 ? 0.0 : 58.0) << k;
    }
    sim.advance();
  }
  EXPECT_GT(sim.state().depth_m, 0.3);
  EXPECT_EQ(sim.neutral_steps(), 50u);
  EXPECT_EQ(sim.state().step_k, 200u);
  EXPECT_EQ(sim.state().seq, 201u);
}

TEST(SimVehicle, RejectedCommandsNeverReachThePlant) {
  core::VehicleParams v;
  ContractParams cp = armed_params(0);
  SimVehicle sim(make_plant(v, std::nullopt, {}, PlantOptions{}, [](const std::string&) {}), cp, v,
                 10 * kMs, 0.01);
  sim.thrust().start(0);
  stack::ThrustSample c;
  c.seq = 1;
  c.heave_force_n = NAN;
  EXPECT_EQ(sim.thrust().offer(c, {}, 0, 0).reason, guard::Reason::kNonFinite);
  c.heave_force_n = 1e9;
  c.seq = 2;
  EXPECT_EQ(sim.thrust().offer(c, {}, 0, 0).reason, guard::Reason::kEnvelope);
  EXPECT_EQ(sim.tick(0, 0).heave_force_n, 0.0);
  EXPECT_TRUE(sim.tick(0, 0).neutral);
  EXPECT_EQ(sim.thrust().intake().counters().total(), 2u);
  EXPECT_EQ(sim.thrust().contract().counters().commands, 0u) << "watchdog never refreshed";
}

// GIVEN a realtime simulator whose loop was late by 4.5 periods after step 10 WHEN it
// catches up THEN the plant coasted through the missed periods under the last force (the
// same depth as a simulator that was never late, stepped every period with that force), the
// next state's stamp is on the grid within one period before now, and k counts the periods.
TEST(SimVehicle, RealtimeCatchUpCoastsThroughMissedPeriods) {
  core::VehicleParams v;
  auto make = [&] {
    return SimVehicle(make_plant(v, std::nullopt, {}, PlantOptions{}, [](const std::string&) {}),
                      armed_params(0), v, 10 * kMs, 0.01);
  };
  SimVehicle late = make(), ontime = make();
  for (SimVehicle* s : {&late, &ontime}) s->thrust().start(0);
  auto step = [](SimVehicle& s, double u) {
    const Nanos t = s.stamp(s.k());
    stack::ThrustSample c;
    c.stamp_ns = t;
    c.seq = s.k() + 1;
    c.heave_force_n = u;
    ASSERT_TRUE(s.thrust().offer(c, {}, t, t).ok);
    s.tick(t, t);
    s.advance();
  };
  for (int k = 0; k < 10; ++k) {
    step(late, 40.0);
    step(ontime, 40.0);
  }
  EXPECT_EQ(late.catch_up(late.stamp(late.k()) + 3 * kMs), 0u) << "not late: nothing to coast";
  const Nanos now = late.stamp(late.k()) + 55 * kMs;  // 5.5 periods after the state of step 10
  EXPECT_EQ(late.catch_up(now), 4u);
  EXPECT_EQ(late.k(), 14u);
  EXPECT_LE(late.stamp(late.k() + 1), now);
  EXPECT_GT(late.stamp(late.k() + 1), now - 10 * kMs);
  // the on-time simulator holds 40 N over the same 4 periods (the watchdog would have gone
  // neutral; the coast is the plant's physics under the force last applied, not a command)
  for (int k = 0; k < 4; ++k) step(ontime, 40.0);
  EXPECT_EQ(ontime.k(), late.k());
  EXPECT_NEAR(late.state().depth_m, ontime.state().depth_m, 1e-12);
  EXPECT_NEAR(late.state().velocity_mps, ontime.state().velocity_mps, 1e-12);
  EXPECT_GT(late.state().depth_m, 0.0);
}

// catch_up under the realtime loop's rule (services/plant_simulator: wait until stamp(k + 1),
// catch_up, publish k + 1), seeded random wake-up delays from 0 to 3.5 periods: it never
// coasts so far that state k + 1 would go out before its stamp, nor so little that it is more
// than a period old, and k counts every period. (The loop's own wait is covered end to end by
// e2e_skew_ahead: a consumer whose clock is d behind must see every state at least d old.)
TEST(SimVehicle, RealtimeStampsNeverRunAheadOfTheClock) {
  core::VehicleParams v;
  SimVehicle s(make_plant(v, std::nullopt, {}, PlantOptions{}, [](const std::string&) {}),
               armed_params(0), v, 10 * kMs, 0.01);
  s.thrust().start(0);
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> late(0.0, 1.0);
  Nanos now = 0;
  std::uint64_t coasted = 0;
  for (int i = 0; i < 5000; ++i) {
    const double u = late(rng);  // mostly on time, 10 % up to 3.5 periods late
    now = std::max(now, s.stamp(s.k() + 1)) +
          static_cast<Nanos>((u < 0.9 ? u * 0.5 : (u - 0.9) * 35.0) * kMs * 10);
    coasted += s.catch_up(now);
    ASSERT_LE(s.stamp(s.k() + 1), now) << "state " << s.k() + 1 << " would go out before its stamp";
    ASSERT_GT(s.stamp(s.k() + 1), now - 10 * kMs)
        << "state " << s.k() + 1 << " more than a period old";
    s.tick(now, now);
    s.advance();
  }
  EXPECT_GT(coasted, 100u) << "the seeded delays must make the loop late";
  EXPECT_EQ(s.k(), 5000u + coasted);
}

}  // namespace
}  // namespace uuv::vehicle
