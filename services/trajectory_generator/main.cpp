// uuv_trajectory_generator — goals in, publish-ahead setpoints and goal status out.
//
//   uuv_trajectory_generator [common options] [--lead N] [--replan-threshold M] [--report FILE]
//
// A thin shell over uuv::stack::TrajectoryGeneratorCore (protocol: services/README.md, step 2):
//  - DepthGoal (command_state: reliable + transient local, so a restarted generator gets the
//    active goal): checked at once (a bad goal is REJECTED with the reason, the active plan
//    continues); an acceptable goal is planned from the next state;
//  - VehicleState k: plans a pending goal, replans when |z - z_d| > --replan-threshold,
//    reports REACHED, and publishes the setpoints for t_{k+1} .. t_{k+lead} (and t_k when a
//    plan starts at state k); in realtime after a backlog only the newest state's setpoints
//    are published (every state still goes through the core in order);
//  - GoalStatus is stamped "now": the wall clock in realtime, the latest state stamp in
//    lockstep.
// The report (--report, JSON, written at exit): states, setpoints, goals, rejected, replans,
// cpu_s, rss_bytes.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <string>
#include <vector>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/dds/service_io.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/service.hpp"

namespace uuv {
namespace {

struct Args {
  int lead = 2;
  double replan_threshold_m = 0.25;
  std::string report;
};

struct Stats {
  std::uint64_t states = 0, setpoints = 0, goals = 0, accepted = 0, rejected = 0, replans = 0,
                reached = 0, aborted = 0;
  std::uint64_t superseded = 0;  ///< realtime backlog: setpoints of older states not published
  std::uint64_t missed_offered = 0, missed_requested = 0;  ///< deadline misses while states flowed
};

/// Periodic-class endpoint options (see services/controller/main.cpp for the lockstep
/// deadline rule: readers request max(ctx deadline, 1 s), writers offer min(ctx deadline, 1 s)).
dds::EndpointOptions periodic(const service::Context& ctx, dds::Role role) {
  dds::EndpointOptions o;
  const std::chrono::nanoseconds d(ctx.deadline_ns());
  o.deadline = d;
  if (ctx.clock == service::Clock::Lockstep) {
    o.qos = dds::QosClass::kPeriodicLockstep;
    const std::chrono::nanoseconds stall = std::chrono::seconds(1);  // the profile's value
    o.deadline = role == dds::Role::kReader ? std::max(d, stall) : std::min(d, stall);
  }
  return o;
}

void write_report(const std::string& path, const Stats& s, const service::Context& ctx,
                  double duration_s, std::uint64_t missed_at_exit) {
  if (path.empty()) return;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    ctx.log->error("cannot write the report {}", path);
    return;
  }
  auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  std::fprintf(f, "{\n  \"service\": \"trajectory_generator\",\n  \"clock\": \"%s\",\n",
               ctx.clock == service::Clock::Lockstep ? "lockstep" : "realtime");
  std::fprintf(
      f,
      "  \"states\": %llu,\n  \"setpoints\": %llu,\n  \"goals\": %llu,\n  \"accepted\": %llu,\n"
      "  \"rejected\": %llu,\n  \"replans\": %llu,\n  \"reached\": %llu,\n  \"aborted\": %llu,\n"
      "  \"setpoints_superseded\": %llu,\n",
      u(s.states), u(s.setpoints), u(s.goals), u(s.accepted), u(s.rejected), u(s.replans),
      u(s.reached), u(s.aborted), u(s.superseded));
  std::fprintf(f,
               "  \"deadline_missed_offered\": %llu,\n  \"deadline_missed_requested\": %llu,\n"
               "  \"deadline_missed_total_at_exit\": %llu,\n",
               u(s.missed_offered), u(s.missed_requested), u(missed_at_exit));
  std::fprintf(f, "  \"duration_s\": %.6f,\n  \"cpu_s\": %.6f,\n  \"rss_bytes\": %ld\n}\n",
               duration_s, service::cpu_seconds(), service::resident_bytes());
  std::fclose(f);
}

using dds::DataWakeup;

int run_generator(service::Context& ctx, const Args& a) {
  const auto started = std::chrono::steady_clock::now();
  const bool lockstep = ctx.clock == service::Clock::Lockstep;
  dds::Participant part(dds::ParticipantOptions{ctx.domain_id, ctx.profiles_file,
                                                std::string(dds::kParticipantProfile), ctx.name});
  dds::Subscriber<msg::DepthGoal> goals(part);  // command_state
  DataWakeup wake;                              // declared before the reader whose callback uses it
  dds::Subscriber<msg::VehicleState> states(part, periodic(ctx, dds::Role::kReader),
                                            [&wake] { wake.notify(); });
  dds::Publisher<msg::DepthSetpoint> setpoints(part, periodic(ctx, dds::Role::kWriter));
  dds::Publisher<msg::GoalStatus> statuses(part);  // command_state

  stack::TrajectoryGeneratorCore::Options o;
  o.period_ns = ctx.period_ns;
  o.lead = a.lead;
  // A sample stays usable for 50 ms (5 periods at 100 Hz), and never less than 5 periods.
  o.valid_for_ns = std::max<stack::Nanos>(50'000'000, 5 * ctx.period_ns);
  o.replan_threshold_m = a.replan_threshold_m;
  stack::TrajectoryGeneratorCore gen(ctx.vehicle, o);

  Stats st;
  const std::string& me = ctx.vehicle_id;
  const std::chrono::nanoseconds deadline(ctx.deadline_ns());
  stack::Nanos latest_stamp = 0;
  std::uint64_t status_seq = 0;
  std::vector<msg::DepthGoal> goal_buf;
  std::vector<msg::VehicleState> state_buf;
  std::vector<stack::SetpointSample> sps;
  std::vector<stack::GoalStatusUpdate> sts;
  state_buf.reserve(512);
  sps.reserve(64);
  msg::DepthSetpoint sp_msg = dds::to_msg(stack::SetpointSample{}, me);  // key set once
  sts.reserve(8);

  ctx.log->info("{} clock, {:g} Hz, lead {} period(s), replan threshold {:g} m, max depth {:g} m",
                lockstep ? "lockstep" : "realtime", ctx.rate_hz, a.lead, a.replan_threshold_m,
                ctx.vehicle.max_depth_m);

  auto publish_statuses = [&](std::vector<stack::GoalStatusUpdate>& out,
                              const stack::StateSample* s) {
    for (auto& u : out) {
      u.stamp_ns = lockstep ? latest_stamp : service::wall_ns();
      u.seq = ++status_seq;
      statuses.write(dds::to_msg(u, me));
      const double planned = stack::to_s(u.planned_arrival_ns - u.plan_start_ns);
      switch (u.state) {
        case stack::GoalState::Rejected:
          ++st.rejected;
          ctx.log->warn("goal {} rejected ({:g} m {}): {}", u.goal_id, u.target_depth_m,
                        stack::to_string(u.kind), u.reason);
          break;
        case stack::GoalState::Accepted:
          ++st.accepted;
          ctx.log->info("goal {} accepted: {:g} m {}, plan {:.3f} s from z = {:.3f} m", u.goal_id,
                        u.target_depth_m, stack::to_string(u.kind), planned, s ? s->depth_m : NAN);
          break;
        case stack::GoalState::Active:
          if (!u.reason.empty()) {  // "replanned from the current state"
            ++st.replans;
            ctx.log->info("goal {} {}: z = {:.3f} m, new plan {:.3f} s", u.goal_id, u.reason,
                          s ? s->depth_m : NAN, planned);
          }
          break;
        case stack::GoalState::Reached:
          ++st.reached;
          ctx.log->info("goal {} reached: {:g} m (holding)", u.goal_id, u.target_depth_m);
          break;
        case stack::GoalState::Aborted:
          ++st.aborted;
          ctx.log->info("goal {} aborted: {}", u.goal_id, u.reason);
          break;
      }
    }
  };

  while (!dds::shutdown_requested()) {
    wake.wait(deadline);

    goal_buf.clear();
    goals.take_all(goal_buf);
    for (const auto& m : goal_buf) {
      if (m.vehicle_id() != me) continue;
      ++st.goals;
      const stack::Goal g = dds::from_msg(m);
      ctx.log->debug("goal {} received: {:g} m {} (arrival {:g} s)", g.id, g.depth_m,
                     stack::to_string(g.kind), g.arrival_time_s);
      auto out = gen.on_goal(g, nullptr);  // an acceptable goal is planned at the next state
      publish_statuses(out, nullptr);
    }

    state_buf.clear();
    states.take_all(state_buf);
    // Realtime with a backlog (the generator was starved of CPU): every state still goes
    // through the core in order, but only the newest one's setpoints are published - the
    // older ones are for times the controller has already answered, and a burst of them
    // would only crowd the readers' few history slots.
    const msg::VehicleState* newest = nullptr;
    if (!lockstep)
      for (const auto& m : state_buf)
        if (m.vehicle_id() == me) newest = &m;
    for (const auto& m : state_buf) {
      if (m.vehicle_id() != me) continue;
      ++st.states;
      const stack::StateSample s = dds::from_msg(m);
      latest_stamp = s.stamp_ns;
      sps.clear();
      sts.clear();
      gen.on_state(s, sps, sts);
      if (lockstep || &m == newest) {
        for (const auto& x : sps) {
          dds::fill(sp_msg, x);
          setpoints.write(sp_msg);
        }
        st.setpoints += sps.size();
      } else {
        st.superseded += sps.size();
      }
      if (!sts.empty()) publish_statuses(sts, &s);
      // Deadline misses as of the last state (the shutdown's misses do not count).
      st.missed_offered = setpoints.offered_deadline_missed();
      st.missed_requested = states.requested_deadline_missed();
    }
  }

  ctx.log->info("stopping: {} states, {} setpoints, {} goals ({} rejected), {} replans", st.states,
                st.setpoints, st.goals, st.rejected, st.replans);
  write_report(a.report, st, ctx,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
               setpoints.offered_deadline_missed() + states.requested_deadline_missed());
  return 0;
}

int entry(int argc, char** argv) {
  Args a;
  return service::run(
      argc, argv, "trajectory_generator",
      [&](CLI::App& app) {
        app.add_option("--lead", a.lead, "setpoints published ahead per state [periods]")
            ->check(CLI::Range(1, 20));
        app.add_option("--replan-threshold", a.replan_threshold_m,
                       "replan from the state when |z - z_d| exceeds this [m]")
            ->check(CLI::PositiveNumber);
        app.add_option("--report", a.report, "JSON report written at exit");
      },
      [&](service::Context& ctx) { return run_generator(ctx, a); });
}

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) { return uuv::entry(argc, argv); }
