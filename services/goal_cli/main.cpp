// uuv_goal — send one depth goal and wait for the trajectory generator's answer (a user
// tool in the spirit of `ros2 action send_goal`).
//
//   uuv_goal [common options] --depth Z [--mode time-optimal|energy-saving|timed]
//            [--arrival-time S] [--goal-id N] [--timeout S]
//
// --depth is parsed with std::strtod, so "nan", "inf" and "-inf" are accepted and sent as
// such (the generator must reject them: this is how the rejection path is exercised).
// Validity is judged by the generator alone (one source of truth): the tool only sends.
// Prints "goal N: accepted", "goal N: active", "goal N: reached", "goal N: rejected: <reason>"
// or "goal N: aborted: <reason>" for the first status of goal N.
// Exit codes: 0 accepted (or active / reached), 3 rejected (or aborted), 1 no answer within
// --timeout (or a DDS failure), 2 bad command line.
// Goal stamp: the wall clock in realtime; in lockstep the latest VehicleState stamp seen
// within 1 s (0 if the simulator is not running).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "goal_request.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/service.hpp"

namespace uuv {
namespace {
using SteadyClock = std::chrono::steady_clock;

struct Args {
  goal::Request request;
  double timeout_s = 10.0;
};

constexpr const char* kFooter = R"(
Prints "goal N: accepted|active|reached" or "goal N: rejected|aborted: <reason>".
Exit codes: 0 accepted (or active/reached), 3 rejected (or aborted), 1 no answer within
--timeout, 2 bad command line. A valid goal is answered at the generator's next vehicle
state; an invalid one at once. The generator ignores a goal id it already handles.

History (late joiners): DepthGoal and GoalStatus are reliable + transient local and keep
the LAST sample per vehicle (per writer). While this tool runs, a generator that (re)starts
receives this tool's goal besides the mission planner's; and the generator's GoalStatus
history then holds the answer to THIS goal, so a bad goal replaces the mission goal's status
for every late joiner. An ACCEPTED goal preempts (aborts) the active goal, which fails a
running mission. A rejected goal leaves the active plan untouched.)";

/// Statuses stamped this much before the goal answer an earlier goal with the same id.
constexpr stack::Nanos kStaleStatusNs = 1'000'000'000;

int run_goal(service::Context& ctx, const Args& a) {
  stack::Goal g;
  std::string error;
  if (!goal::make_goal(a.request, g, error)) {
    std::fprintf(stderr, "goal: --%s\n", error.c_str());
    return 2;
  }

  dds::Participant part(dds::ParticipantOptions{ctx.domain_id, ctx.profiles_file,
                                                std::string(dds::kParticipantProfile), ctx.name});
  dds::Subscriber<msg::GoalStatus> status_in(part);  // command_state
  dds::Publisher<msg::DepthGoal> goal_out(part);     // command_state
  const std::string& me = ctx.vehicle_id;

  if (ctx.clock == service::Clock::Lockstep) {
    dds::EndpointOptions o;
    o.qos = dds::QosClass::kPeriodicLockstep;
    o.deadline = dds::kNoDeadline;  // lockstep writers offer none (service::periodic_endpoint)
    dds::Subscriber<msg::VehicleState> states(part, o);
    const auto end = SteadyClock::now() + std::chrono::seconds(1);
    bool seen = false;
    stack::Nanos latest = 0;
    while (!seen && SteadyClock::now() < end && !dds::shutdown_requested()) {
      if (!states.wait(std::chrono::milliseconds(50))) continue;
      for (const auto& m : states.take_all())
        if (m.vehicle_id() == me) {
          latest = m.stamp_ns();
          seen = true;
        }
    }
    g.stamp_ns = goal::goal_stamp_ns(true, latest, service::wall_ns());
    ctx.log->debug("lockstep goal stamp {:.3f} s{}", stack::to_s(g.stamp_ns),
                   seen ? "" : " (no state seen)");
  } else {
    g.stamp_ns = goal::goal_stamp_ns(false, 0, service::wall_ns());
  }

  goal_out.write(dds::to_msg(g, me));
  ctx.log->info("goal {} sent: depth {} m, {}{} (vehicle {}, domain {})", g.id, g.depth_m,
                stack::to_string(g.kind),
                g.kind == stack::GoalKind::TimedArrival
                    ? ", arrival " + std::to_string(g.arrival_time_s) + " s"
                    : "",
                me, ctx.domain_id);

  const auto end = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                            std::chrono::duration<double>(a.timeout_s));
  std::vector<msg::GoalStatus> buf;
  while (SteadyClock::now() < end && !dds::shutdown_requested()) {
    if (!status_in.wait(std::chrono::milliseconds(100))) continue;
    buf.clear();
    status_in.take_all(buf);
    for (const auto& m : buf) {
      if (m.vehicle_id() != me || m.goal_id() != g.id) continue;
      // A status of an earlier goal with the same id (transient-local history) is older.
      if (m.stamp_ns() < g.stamp_ns - kStaleStatusNs) continue;
      const stack::GoalStatusUpdate u = dds::from_msg(m);
      switch (u.state) {
        case stack::GoalState::Accepted:
        case stack::GoalState::Active:
        case stack::GoalState::Reached:
          std::printf("goal %u: %s\n", g.id, stack::to_string(u.state));
          std::fflush(stdout);
          if (u.planned_arrival_ns > u.plan_start_ns)
            ctx.log->info("goal {}: planned {:.3f} s", g.id,
                          stack::to_s(u.planned_arrival_ns - u.plan_start_ns));
          return 0;
        case stack::GoalState::Rejected:
        case stack::GoalState::Aborted:
          std::printf("goal %u: %s: %s\n", g.id, stack::to_string(u.state), u.reason.c_str());
          std::fflush(stdout);
          return 3;
      }
    }
  }
  std::printf("goal %u: no answer within %g s\n", g.id, a.timeout_s);
  std::fprintf(
      stderr,
      "goal: no GoalStatus for goal %u within %g s. Is uuv_trajectory_generator running on "
      "domain %u for vehicle '%s', with vehicle states flowing (a valid goal is answered at "
      "the next state)? A goal id the generator already handles is ignored as a "
      "re-delivery: use a new --goal-id.\n",
      g.id, a.timeout_s, ctx.domain_id, me.c_str());
  return 1;
}

int entry(int argc, char** argv) {
  Args a;
  return service::run(
      argc, argv, "goal",
      [&](CLI::App& app) {
        app.description("uuv goal: send one depth goal, wait for the generator's answer");
        app.add_option("--depth", a.request.depth,
                       "target depth [m], positive down (strtod: nan/inf accepted)")
            ->required();
        app.add_option("--mode", a.request.mode, "time-optimal | energy-saving | timed")
            ->check(CLI::IsMember({"time-optimal", "energy-saving", "timed"}));
        app.add_option("--arrival-time", a.request.arrival_time_s,
                       "timed: duration from the plan start to the arrival [s]");
        app.add_option("--goal-id", a.request.goal_id, "goal id (default: time based)")
            ->check(CLI::Range(1u, 0xffffffffu));
        app.add_option("--timeout", a.timeout_s, "wait at most this long for the answer [s]")
            ->check(CLI::PositiveNumber);
        app.footer(kFooter);
      },
      [&](service::Context& ctx) { return run_goal(ctx, a); });
}

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) { return uuv::entry(argc, argv); }
