// uuv::service runtime pieces that need no timing: the stack clock, the periodic loop's
// bookkeeping (synthetic time points), the stall detector, the endpoint rule, dispatch and
// the JSON report.
#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uuv/service/runtime.hpp"
#include "uuv/service/thrust_input.hpp"

using namespace uuv;
using namespace uuv::service;
using std::chrono::milliseconds;

TEST(StackClock, LockstepFollowsAcceptedStatesOnlyForward) {
  StackClock c(Clock::Lockstep);
  EXPECT_TRUE(c.lockstep());
  EXPECT_EQ(c.now(), 0);
  c.on_state(20'000'000);
  EXPECT_EQ(c.now(), 20'000'000);
  c.on_state(10'000'000);  // an older state never moves simulated time back
  EXPECT_EQ(c.now(), 20'000'000);
}

TEST(StackClock, RealtimeIsTheWallClock) {
  StackClock c(Clock::Realtime);
  c.on_state(5);
  const Nanos before = wall_ns();
  const Nanos now = c.now();
  EXPECT_GE(now, before);
  EXPECT_EQ(c.latest_state_ns(), 5);
}

TEST(Rate, TicksOnAnAbsoluteGridAndCountsOverruns) {
  const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::seconds(100);
  Rate r(10'000'000, t0);
  EXPECT_EQ(r.due(), t0 + milliseconds(10));
  r.advance(t0 + milliseconds(13));  // late, but less than a period: no drift, no overrun
  EXPECT_EQ(r.due(), t0 + milliseconds(20));
  EXPECT_EQ(r.overruns(), 0u);
  r.advance(t0 + milliseconds(45));  // more than a period late: overrun, resync at 45
  EXPECT_EQ(r.overruns(), 1u);
  EXPECT_EQ(r.due(), t0 + milliseconds(55));
  r.advance(t0 + milliseconds(55));
  EXPECT_EQ(r.ticks(), 3u);
  EXPECT_EQ(r.due(), t0 + milliseconds(65));
}

TEST(StallDetector, WarnsPeriodicallyFailsOnceAndResetsOnProgress) {
  StallDetector d(1'000, 5'000, 0);
  EXPECT_EQ(d.check(500), StallDetector::Verdict::Ok);
  EXPECT_EQ(d.check(1'000), StallDetector::Verdict::Warn);
  EXPECT_EQ(d.check(1'500), StallDetector::Verdict::Ok);
  EXPECT_EQ(d.check(2'000), StallDetector::Verdict::Warn);
  d.progress(2'100);
  EXPECT_EQ(d.check(3'000), StallDetector::Verdict::Ok);
  EXPECT_EQ(d.check(3'100), StallDetector::Verdict::Warn);
  EXPECT_EQ(d.check(7'100), StallDetector::Verdict::Fail);
  EXPECT_EQ(d.check(7'200), StallDetector::Verdict::Warn);  // Fail once, the warnings go on
  EXPECT_EQ(d.warnings(), 4u);
  StallDetector never(1'000, 0, 0);
  EXPECT_NE(never.check(1'000'000'000), StallDetector::Verdict::Fail);
}

TEST(Endpoints, PeriodicDeadlineRule) {
  Context ctx;
  ctx.period_ns = 10'000'000;
  ctx.deadline_periods = 2.5;
  auto r = periodic_endpoint(ctx, uuv::dds::Role::kReader);
  EXPECT_FALSE(r.qos.has_value());
  EXPECT_EQ(*r.deadline, std::chrono::nanoseconds(25'000'000));
  ctx.clock = Clock::Lockstep;
  r = periodic_endpoint(ctx, uuv::dds::Role::kReader);
  const auto w = periodic_endpoint(ctx, uuv::dds::Role::kWriter);
  EXPECT_EQ(*r.qos, uuv::dds::QosClass::kPeriodicLockstep);
  EXPECT_EQ(*r.deadline, uuv::dds::kNoDeadline);  // lockstep readers request none
  EXPECT_EQ(*w.deadline, uuv::dds::kNoDeadline);  // and writers offer none
  EXPECT_EQ(*monitor_endpoint(ctx).deadline, uuv::dds::kNoDeadline);
}

TEST(Endpoints, DispatchOptionAndOnData) {
  Context ctx;
  EXPECT_EQ(dispatch(ctx), Dispatch::Listener);  // --dispatch listener is the default
  ctx.listener_dispatch = false;
  EXPECT_EQ(dispatch(ctx), Dispatch::Loop);
  int handled = 0;
  Wakeup w;
  on_data(Dispatch::Listener, w, [&] { ++handled; })();
  EXPECT_EQ(handled, 1);
  on_data(Dispatch::Loop, w, [&] { ++handled; })();
  EXPECT_EQ(handled, 1);
  EXPECT_TRUE(w.wait(std::chrono::nanoseconds(0)));  // the loop was woken instead
}

TEST(Report, SharedFieldsServiceFieldsEscapingAndNull) {
  Report rep("controller", Clock::Lockstep, 100.0);
  rep["states"] = 42;
  rep["file"] = "a \"quoted\"\nname\\";
  rep["max"] = NAN;
  rep["duration_s"] = -1;  // a service field never overrides a shared one
  rep.input("uuv/depth_setpoint");
  rep.rejected("uuv/vehicle_state", "non_finite", 3);
  rep.rejected("uuv/vehicle_state", "stale", 0);
  struct Endpoint {
    std::uint64_t offered = 0;
    std::uint64_t requested = 0;
    std::uint64_t offered_deadline_missed() const { return offered; }
    std::uint64_t requested_deadline_missed() const { return requested; }
  };
  Endpoint writer_a{3, 0};
  Endpoint writer_b{1, 0};
  Endpoint reader{0, 3};
  rep.count_offered(writer_a);
  rep.count_offered(writer_b);
  rep.count_requested(reader);
  const nlohmann::json j = nlohmann::json::parse(rep.to_json().dump());
  EXPECT_EQ(j["service"], "controller");
  EXPECT_EQ(j["clock"], "lockstep");
  EXPECT_EQ(j["rate_hz"], 100.0);
  EXPECT_GE(j["duration_s"].get<double>(), 0.0);
  EXPECT_GT(j["cpu_s"].get<double>(), 0.0);
  EXPECT_GT(j["rss_bytes"].get<long>(), 0);
  EXPECT_EQ(j["deadline_misses"], 7);
  EXPECT_EQ(j["deadline_missed_offered"], 4);
  EXPECT_EQ(j["deadline_missed_requested"], 3);
  EXPECT_EQ(j["deadline_missed_total_at_exit"], 7);
  // Frozen: later misses (the shutdown's) show only in the total at exit.
  rep.freeze_deadlines();
  writer_b.offered = 5;
  reader.requested = 4;
  const nlohmann::json k = rep.to_json();
  EXPECT_EQ(k["deadline_misses"], 7);
  EXPECT_EQ(k["deadline_missed_offered"], 4);
  EXPECT_EQ(k["deadline_missed_total_at_exit"], 12);
  EXPECT_EQ(j["rejected_inputs"]["uuv/vehicle_state"]["non_finite"], 3);
  EXPECT_FALSE(j["rejected_inputs"]["uuv/vehicle_state"].contains("stale"));
  EXPECT_TRUE(j["rejected_inputs"]["uuv/depth_setpoint"].empty());
  EXPECT_EQ(j["states"], 42);
  EXPECT_EQ(j["file"], "a \"quoted\"\nname\\");
  EXPECT_TRUE(j["max"].is_null());
}

TEST(Report, WritesAFileAndLogsAnUnwritablePath) {
  auto log = std::make_shared<spdlog::logger>("t", std::make_shared<spdlog::sinks::null_sink_mt>());
  Report rep("x", Clock::Realtime, 50.0);
  const std::string path = ::testing::TempDir() + "uuv_report_test.json";
  ASSERT_TRUE(rep.write(path, *log));
  std::ifstream f(path);
  const auto j = nlohmann::json::parse(f);
  EXPECT_EQ(j["service"], "x");
  std::remove(path.c_str());
  EXPECT_TRUE(rep.write("", *log));
  EXPECT_FALSE(rep.write("/nonexistent-dir/r.json", *log));
}

TEST(SpeedMeter, StackTimeOverWallTime) {
  SpeedMeter m;
  EXPECT_FALSE(m.valid());
  for (Nanos k = 0; k <= 100; ++k)
    m.on_state(k * 10'000'000, 5'000'000'000 + k * 200'000);  // 200 us per 10 ms step
  ASSERT_TRUE(m.valid());
  EXPECT_DOUBLE_EQ(m.sim_s(), 1.0);
  EXPECT_DOUBLE_EQ(m.wall_s(), 0.02);
  EXPECT_NEAR(m.speed(), 50.0, 1e-9);
  EXPECT_NE(m.text().find("50.0x real time"), std::string::npos);
  Report rep("x", Clock::Lockstep, 100);
  m.report(rep);
  EXPECT_NEAR(rep.to_json()["speed_x"].get<double>(), 50.0, 1e-9);
}

namespace {
stack::StateSample state_k(std::uint64_t k) {
  stack::StateSample s;
  s.stamp_ns = static_cast<Nanos>(k) * 10'000'000;
  s.step_k = k;
  s.seq = k + 1;
  s.depth_m = 1.0;
  return s;
}
uuv::dds::SampleMeta meta_of(std::uint8_t writer, std::int64_t writer_seq) {
  uuv::dds::SampleMeta m;
  m.writer[0] = writer;
  m.writer_seq = writer_seq;
  return m;
}
}  // namespace

// GIVEN a lockstep monitor that lost 30 states of the simulator's stream WHEN the stream
// goes on THEN it is accepted again (not "future" forever), a republished state is a
// repeat, and a far-future state of another writer is rejected and counted.
TEST(Guarded, LockstepStreamSurvivesLostSamplesAndRejectsOthers) {
  auto log = std::make_shared<spdlog::logger>("t", std::make_shared<spdlog::sinks::null_sink_mt>());
  guard::Envelope env;
  guard::InnovationGate gate;
  gate.enabled = false;
  StateInput in("uuv/vehicle_state", guard::StateGuard(env, guard::TimeRules{}, gate), 10'000'000,
                false);
  StackClock clock(Clock::Lockstep);
  auto feed = [&](std::uint64_t k, std::uint8_t w, std::int64_t wseq) {
    const Input r = in.check(state_k(k), meta_of(w, wseq), clock.now(), *log);
    if (r == Input::kAccepted) clock.on_state(state_k(k).stamp_ns);
    return r;
  };
  EXPECT_EQ(feed(0, 1, 1), Input::kAccepted);
  EXPECT_EQ(feed(0, 1, 1), Input::kRepeat);
  EXPECT_EQ(feed(1, 1, 2), Input::kAccepted);
  EXPECT_EQ(feed(32, 1, 33), Input::kAccepted);  // 30 states lost: 300 ms > max_future
  stack::StateSample bad = state_k(5000);        // another writer, 50 s ahead
  EXPECT_EQ(in.check(bad, meta_of(2, 1), clock.now(), *log), Input::kRejected);
  Report rep("planner", Clock::Lockstep, 100);
  in.report(rep);
  EXPECT_EQ(rep.to_json()["rejected_inputs"]["uuv/vehicle_state"]["future"], 1);
}

// The lockstep simulator re-sends state 0 (a new DDS sample each time) until it is answered:
// 200 repeats (2 s at 10 ms) are not 200 lost states, so state 1 is accepted, not stale.
TEST(Guarded, LockstepRepeatsOfStateZeroAreNotLostSamples) {
  auto log = std::make_shared<spdlog::logger>("t", std::make_shared<spdlog::sinks::null_sink_mt>());
  guard::InnovationGate gate;
  gate.enabled = false;
  guard::TimeRules rules;
  rules.max_age_ns = 500'000'000;
  rules.max_future_ns = 100'000'000;
  StateInput in("uuv/vehicle_state", guard::StateGuard(guard::Envelope{}, rules, gate), 10'000'000,
                false);
  StackClock clock(Clock::Lockstep);
  ASSERT_EQ(in.check(state_k(0), meta_of(1, 1), clock.now(), *log), Input::kAccepted);
  clock.on_state(0);
  for (std::int64_t w = 2; w <= 201; ++w)
    ASSERT_EQ(in.check(state_k(0), meta_of(1, w), clock.now(), *log), Input::kRepeat);
  EXPECT_EQ(in.check(state_k(1), meta_of(1, 202), clock.now(), *log), Input::kAccepted);
  EXPECT_EQ(in.rejected(), 0u);
}

// service::run: the runtime's own options (--report, --dispatch) exist only where a service
// asks for them (kReportOption / kDispatchOption); elsewhere they are unknown (exit 2).
TEST(Run, RuntimeOptionsOnlyWhenAsked) {
  const std::string src = UUV_SOURCE_DIR;
  const std::string veh = src + "/configs/vehicles/seamor.yaml",
                    prof = src + "/configs/dds/profiles.xml";
  auto call = [&](const std::string& name, std::vector<std::string> extra_args, unsigned extra,
                  Context* seen) {
    std::vector<std::string> args = {name, "--vehicle", veh, "--profiles", prof};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    return run(
        static_cast<int>(argv.size()), argv.data(), name, {},
        [seen](Context& c) {
          if (seen != nullptr) *seen = c;
          return 0;
        },
        extra);
  };
  Context c;
  EXPECT_EQ(call("opts_both", {"--report", "r.json", "--dispatch", "loop"},
                 kReportOption | kDispatchOption, &c),
            0);
  EXPECT_EQ(c.report_file, "r.json");
  EXPECT_FALSE(c.listener_dispatch);
  EXPECT_EQ(call("opts_default", {}, kReportOption | kDispatchOption, &c), 0);
  EXPECT_EQ(c.report_file, "");
  EXPECT_TRUE(c.listener_dispatch);  // default: listener
  EXPECT_EQ(call("opts_report_only", {"--dispatch", "loop"}, kReportOption, nullptr), 2);
  EXPECT_EQ(call("opts_none", {"--report", "r.json"}, 0, nullptr), 2);
  EXPECT_EQ(call("opts_bad", {"--dispatch", "thread"}, kDispatchOption, nullptr), 2);
}

// GIVEN the runtime's thrust-command input in front of a thruster interface (mock backend)
// WHEN two writers send commands, one of them a non-finite one THEN accepted commands reach
// the contract, the bad one is dropped and counted by reason, and the report carries
// rejected_inputs and commands_by_writer (the keys tests/security and bench/ read).
TEST(ThrustInput, CountsEveryWriterAndRejectsAtTheBoundary) {
  auto log = std::make_shared<spdlog::logger>("t", std::make_shared<spdlog::sinks::null_sink_mt>());
  core::VehicleParams v;
  v.limits.low_n = -100.0;
  v.limits.high_n = 100.0;
  vehicle::ContractParams p;
  p.arm = true;
  p.arm_delay_ns = 0;
  p.watchdog_ns = 1'000'000'000;
  vehicle::MockBackend mock;
  vehicle::ThrusterInterface thrust(p, mock, v);
  ThrustInput in(thrust, false);  // lockstep: judged at the given stack time
  thrust.start(0);
  auto cmd = [](std::uint64_t seq, double f) {
    stack::ThrustSample c;
    c.seq = seq;
    c.stamp_ns = static_cast<Nanos>(seq) * 10'000'000;
    c.state_step_k = seq;
    c.heave_force_n = f;
    return uuv::dds::to_msg(c, "uuv");
  };
  EXPECT_TRUE(in.offer(cmd(1, 12.5), meta_of(1, 1), 10'000'000, 10'000'000, *log).ok);
  thrust.contract().update(10'000'000);
  EXPECT_DOUBLE_EQ(mock.heave_force_n(), 12.5);
  EXPECT_FALSE(in.offer(cmd(2, std::nan("")), meta_of(1, 2), 20'000'000, 20'000'000, *log).ok);
  EXPECT_TRUE(in.offer(cmd(1, -3.0), meta_of(2, 1), 20'000'000, 20'000'000, *log).ok);
  EXPECT_EQ(in.received(), 3u);
  EXPECT_EQ(in.rejected(), 1u);
  EXPECT_EQ(in.by_writer().writers(), 2u);
  EXPECT_EQ(in.by_writer().switches(), 1u);
  Report rep("plant_simulator", Clock::Lockstep, 100);
  in.report(rep);
  const auto j = rep.to_json();
  EXPECT_EQ(j["rejected_inputs"]["uuv/thrust_command"]["non_finite"], 1);
  EXPECT_EQ(j["commands_by_writer"]["writers"], 2);
  EXPECT_EQ(j["commands_by_writer"]["samples"].size(), 2u);
}
