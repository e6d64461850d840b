// uuv::vehicle step bookkeeping: the run length, the simulator's lockstep wait for the
// answer to state k, the depth sensor's tick grid and its start-up option checks.
#include <gtest/gtest.h>

#include "uuv/vehicle/stepping.hpp"

namespace uuv::vehicle {
namespace {

constexpr Nanos kMs = 1'000'000;

TEST(StepLimit, DurationToStepsAndUntilStopped) {
  EXPECT_FALSE(step_limit(0.0, 100.0).has_value());
  EXPECT_FALSE(step_limit(-1.0, 100.0).has_value());
  EXPECT_EQ(step_limit(2.3, 100.0), std::uint64_t{230});  // 229.99999999999997 without 1e-9
  EXPECT_EQ(step_limit(2.0, 100.0), std::uint64_t{200});
  EXPECT_EQ(step_limit(0.015, 100.0), std::uint64_t{1});
}

TEST(LockstepWait, OnlyTheFirstAnswerForExactlyStepKCounts) {
  LockstepWait w(1000 * kMs);
  w.begin(5, 0);
  EXPECT_FALSE(w.wants(4));  // a stale answer is not offered
  EXPECT_FALSE(w.wants(6));
  EXPECT_TRUE(w.wants(5));
  EXPECT_FALSE(w.done());
  w.answered();
  EXPECT_TRUE(w.done());
  EXPECT_FALSE(w.wants(5));  // a second answer to the same state is not offered
  w.begin(6, 10 * kMs);      // the next step starts unanswered
  EXPECT_FALSE(w.done());
  EXPECT_TRUE(w.wants(6));
}

TEST(LockstepWait, StateZeroIsRepublishedUntilTheStartupDeadline) {
  LockstepWait w(250 * kMs, 100 * kMs);
  w.begin(0, 0);
  EXPECT_EQ(w.poll(50 * kMs), LockstepWait::Action::kWait);
  EXPECT_EQ(w.wait_ns(50 * kMs), 100 * kMs);
  EXPECT_EQ(w.poll(100 * kMs), LockstepWait::Action::kRepublish);
  EXPECT_EQ(w.poll(150 * kMs), LockstepWait::Action::kWait);  // rescheduled to 200 ms
  EXPECT_EQ(w.poll(200 * kMs), LockstepWait::Action::kRepublish);
  EXPECT_EQ(w.wait_ns(200 * kMs), 50 * kMs);  // never blocks past the deadline
  EXPECT_EQ(w.poll(250 * kMs), LockstepWait::Action::kStartupTimeout);
  EXPECT_EQ(w.wait_ns(300 * kMs), 0);
}

// The first re-sends come fast (a reader that matched just after state 0 waits 10 ms, not
// 100), then at the normal period: a late reader meets few samples it must be positioned past.
TEST(LockstepWait, TheFirstRepublishesOfStateZeroComeFastThenSlow) {
  LockstepWait w(10'000 * kMs, 100 * kMs, 10 * kMs, 3);
  w.begin(0, 0);
  EXPECT_EQ(w.poll(5 * kMs), LockstepWait::Action::kWait);
  EXPECT_EQ(w.wait_ns(5 * kMs), 10 * kMs);  // blocks no longer than the next fast re-send
  for (Nanos t : {10 * kMs, 20 * kMs, 30 * kMs})
    EXPECT_EQ(w.poll(t), LockstepWait::Action::kRepublish) << t;
  EXPECT_EQ(w.poll(40 * kMs), LockstepWait::Action::kWait);  // then every 100 ms
  EXPECT_EQ(w.wait_ns(40 * kMs), 100 * kMs);
  EXPECT_EQ(w.poll(129 * kMs), LockstepWait::Action::kWait);
  EXPECT_EQ(w.poll(130 * kMs), LockstepWait::Action::kRepublish);
  EXPECT_EQ(w.poll(200 * kMs), LockstepWait::Action::kWait);
  EXPECT_EQ(w.poll(230 * kMs), LockstepWait::Action::kRepublish);
  w.answered();
  w.begin(1, 240 * kMs);  // later steps: never re-sent
  EXPECT_EQ(w.poll(1000 * kMs), LockstepWait::Action::kWait);
}

TEST(LockstepWait, LaterStepsHaveNoBoundOfTheirOwn) {
  // The stall detector of the caller is the only wall-clock bound after state 0.
  LockstepWait w(250 * kMs, 100 * kMs);
  w.begin(1, 0);
  for (Nanos t = 0; t < 100'000 * kMs; t += 50 * kMs) {
    ASSERT_EQ(w.poll(t), LockstepWait::Action::kWait) << t;
    ASSERT_EQ(w.wait_ns(t), 100 * kMs);
  }
}

TEST(LockstepWait, AnAnsweredStateZeroNeverTimesOut) {
  LockstepWait w(250 * kMs, 100 * kMs);
  w.begin(0, 0);
  w.answered();
  EXPECT_EQ(w.poll(1000 * kMs), LockstepWait::Action::kWait);
}

TEST(SensorGrid, LateTicksSkipToTheCurrentGridPointAndCountOverruns) {
  SensorGrid g(10 * kMs);
  EXPECT_EQ(g.due(3), 30 * kMs);
  EXPECT_EQ(g.reached(3, 35 * kMs), 3u);  // late by less than a period: on time
  EXPECT_EQ(g.reached(3, 40 * kMs), 3u);  // exactly one period late: still tick 3
  EXPECT_EQ(g.overruns(), 0u);
  EXPECT_EQ(g.reached(3, 40 * kMs + 1), 4u);  // more than a period late: skip to 4
  EXPECT_EQ(g.overruns(), 1u);
  EXPECT_EQ(g.reached(5, 93 * kMs), 9u);  // four ticks skipped
  EXPECT_EQ(g.overruns(), 5u);
}

TEST(SensorOptions, StartupChecksNameTheOption) {
  SensorSourceOptions o;
  o.csv = "dive.csv";
  EXPECT_EQ(check_sensor_options(o, false, true, "9600"), "");
  EXPECT_NE(check_sensor_options(o, true, true, "9600").find("--clock lockstep"),
            std::string::npos);
  o.csv.clear();
  EXPECT_EQ(check_sensor_options(o, false, true, "9600"), "--backend file needs --csv");
  o.backend = "serial";
  EXPECT_EQ(check_sensor_options(o, false, true, "9600"), "--backend serial needs --device");
  o.device = "/dev/ttyUSB0";
  o.baud = 12345;
  EXPECT_EQ(check_sensor_options(o, false, false, "9600, 115200"),
            "--baud 12345: supported: 9600, 115200");
  EXPECT_EQ(check_sensor_options(o, false, true, "9600, 115200"), "");  // no --csv needed
}

}  // namespace
}  // namespace uuv::vehicle
