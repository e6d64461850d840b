// uuv_mission_planner — runs a mission file leg by leg: one DepthGoal at a time.
//
//   uuv_mission_planner [common options] --mission FILE [--report FILE] [--answer-timeout S]
//                       [--status-period S] [--goal-id-base N] [--arm-timeout S]
//
// The first goal goes out only once uuv/thruster_status of this vehicle says armed (driver or
// simulator; --arm-timeout bounds the wait, 0 = do not wait); in lockstep it is stamped with
// that status's state time, so the generator starts it at a reproducible step.
// A thin shell over uuv::stack::MissionSequencer: publishes the current goal once whenever
// its id changes (reliable + transient local: a generator that (re)starts later gets it),
// stamped on the stack clock with the state at which the previous leg ended; feeds the
// sequencer GoalStatus, VehicleState (after guard::StateGuard), DepthSetpoint (SetpointGuard)
// and ThrustCommand (CommandGuard; interleaved with the states they answer,
// stack::CommandInterleaver).
// Output: "status: <progress>" every --status-period (uuv_launch's live line), at the end the
// per-leg table and "speed: ..." (stack time / wall time: a lockstep run's speed).
// Exit codes: 0 completed, 2 bad command line / mission file, 3 mission failed (a leg was
// rejected, aborted, not reached in time, or a goal got no answer within --answer-timeout),
// 4 interrupted (SIGINT/SIGTERM), 1 runtime failure. Not armed within --arm-timeout: exit 3. The
// --report (service::Report) is written in every case: mission, file, goal_id_base, outcome,
// failure, legs[], speed_x.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "planner_report.hpp"
#include "uuv/config/mission_config.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/runtime.hpp"

namespace uuv {
namespace {
using service::mono_ns;
using stack::Nanos;

int run_planner(service::Context& ctx, const Args& a) {
  const std::uint32_t id_base = a.goal_id_base != 0 ? a.goal_id_base : default_goal_id_base();
  config::MissionSpec spec;
  try {
    spec = config::load_mission(a.mission);
  } catch (const config::ConfigError& e) {
    write_report(ctx, a, {}, nullptr, id_base, "error", e.what());
    throw;  // service::run: message on stderr, exit code 2
  }
  if (spec.legs.size() > kMaxLegs) {
    const std::string why = a.mission + ": legs: at most 10000 legs per mission";
    std::fprintf(stderr, "mission_planner: %s\n", why.c_str());
    spec.legs.clear();
    write_report(ctx, a, spec, nullptr, id_base, "error", why);
    return 2;
  }
  const std::vector<stack::MissionLegSpec> legs(spec.legs.begin(), spec.legs.end());
  stack::MissionSequencer seq(legs, ctx.vehicle.energy, id_base);
  seq.order_status_by_stamp(ctx.lockstep());  // a lagging state reader decides at the same state
  stack::CommandInterleaver cmds;
  service::SpeedMeter speed;
  service::StackClock clock(ctx.clock);
  service::StateInput state_guard = service::state_input(ctx);
  service::SetpointInput sp_guard = service::setpoint_input(ctx, true);
  service::CommandInput cmd_guard = service::command_input(ctx);

  dds::Participant part(service::participant_options(ctx));
  dds::Publisher<msg::DepthGoal> goal_out(part);                                   // command_state
  dds::Subscriber<msg::GoalStatus> status_in(part, service::vehicle_reader(ctx));  // command_state
  dds::EndpointOptions
      thr_opts;  // status class (reliable, transient local); only watched: no deadline
  thr_opts.deadline = dds::kNoDeadline;
  thr_opts.history_depth =
      64;  // 6.4 s of 10 Hz statuses: a lagging planner still sees the FIRST armed one
  dds::Subscriber<msg::ThrusterStatus> thr_in(part, service::vehicle_reader(ctx, thr_opts));
  service::Wakeup wake;  // declared before the reader whose callback uses it
  // Woken by every state. Monitoring readers (no deadline: they drive no failsafe); in lockstep
  // KEEP_ALL, so a planner that lags back-pressures the loop instead of losing samples.
  dds::Subscriber<msg::VehicleState> state_in(part, service::monitor_endpoint(ctx),
                                              [&wake] { wake.notify(); });
  state_in.listen();
  dds::Subscriber<msg::DepthSetpoint> sp_in(
      part, service::monitor_endpoint(ctx));  // one observation per state
  dds::Subscriber<msg::ThrustCommand> cmd_in(part, service::monitor_endpoint(ctx));
  ctx.log->info("mission '{}' ({}): {} legs, goal ids {}..{}, {} clock", spec.name, spec.file,
                spec.legs.size(), id_base, id_base + spec.legs.size() - 1,
                service::to_string(ctx.clock));

  const std::string& me = ctx.vehicle_id;
  const Nanos answer_bound = stack::from_s(a.answer_timeout_s),
              status_period = stack::from_s(a.status_period_s);
  const auto wait_step = std::min<Nanos>(ctx.deadline_ns(), 50'000'000);
  std::uint32_t published = 0;
  bool answered = false;
  std::uint64_t goal_seq = 0;
  Nanos published_at = 0, next_status = mono_ns();
  std::vector<msg::GoalStatus> st_buf;
  std::vector<msg::VehicleState> state_buf;
  std::vector<msg::DepthSetpoint> sp_buf;
  std::vector<msg::ThrustCommand> cmd_buf;
  std::vector<msg::ThrusterStatus> thr_buf;
  std::vector<dds::SampleMeta> meta;
  meta.reserve(512);
  st_buf.reserve(64);
  state_buf.reserve(512);
  sp_buf.reserve(512);
  cmd_buf.reserve(512);
  std::string outcome, failure;

  // The first goal waits for armed thrusters (stack::ArmingGate; lockstep: a hold goal until then).
  stack::ArmingGate arming(
      {a.arm_timeout_s > 0, stack::from_s(a.arm_timeout_s), ctx.lockstep(),
       id_base + static_cast<std::uint32_t>(spec.legs.size()), ctx.vehicle.max_depth_m},
      mono_ns());
  if (arming.waits())
    ctx.log->info(
        "waiting for uuv/thruster_status of '{}' to say armed before the first goal (--arm-timeout "
        "{:g} s)",
        me, a.arm_timeout_s);

  auto publish_goal = [&] {
    if (!arming.armed()) return;
    std::optional<stack::Goal> g = seq.current_goal(arming.goal_stamp(published == 0, clock.now()));
    if (!g || g->id == published) return;
    g->seq = ++goal_seq;
    goal_out.write(dds::to_msg(*g, me));
    published = g->id;
    answered = false;
    published_at = mono_ns();
    const auto& leg = spec.legs[seq.leg()];
    if (g->kind == stack::GoalKind::TimedArrival)
      ctx.log->info("leg {}/{}: goal {} -> {:g} m {} in {:g} s", seq.leg() + 1, seq.leg_count(),
                    g->id, g->depth_m, stack::to_string(g->kind), g->arrival_time_s);
    else
      ctx.log->info("leg {}/{}: goal {} -> {:g} m {} (hold {:g} s, tolerance {:g} m)",
                    seq.leg() + 1, seq.leg_count(), g->id, g->depth_m, stack::to_string(g->kind),
                    leg.hold_s, leg.tolerance_m);
  };

  publish_goal();
  while (seq.outcome() == stack::MissionSequencer::Outcome::Running) {
    if (service::stop_requested()) {
      outcome = failure = "interrupted";
      break;
    }
    wake.wait(std::chrono::nanoseconds(wait_step));
    if (!arming.armed()) {
      service::take_each(thr_in, thr_buf, [&](const stack::ThrusterStatusSample& t) {
        if (arming.on_status(t))
          ctx.log->info("thrusters armed (status t = {:.3f} s): sending the first goal",
                        stack::to_s(t.stamp_ns));
      });
      if (arming.timed_out(mono_ns())) {
        outcome = "failed";
        failure = fmt::format(
            "thrusters of '{}' not armed within --arm-timeout {:g} s (no uuv/thruster_status "
            "with armed = true: is a thruster driver or simulator running for this vehicle and "
            "domain?)",
            me, a.arm_timeout_s);
        break;
      }
    }
    service::take_guarded(sp_in, sp_buf, meta, sp_guard, clock.now(), *ctx.log,
                          [&](const stack::SetpointSample& s) { seq.on_setpoint(s); });
    service::take_each(status_in, st_buf, [&](const stack::GoalStatusUpdate& u) {
      if (u.goal_id == published && published != 0) {
        if (!answered || u.state != stack::GoalState::Active)
          ctx.log->info("goal {}: {}{}{}", u.goal_id, stack::to_string(u.state),
                        u.reason.empty() ? "" : ": ", u.reason);
        answered = true;
      }
      seq.on_status(u);
    });
    service::take_guarded(cmd_in, cmd_buf, meta, cmd_guard, clock.now(), *ctx.log,
                          [&](const stack::ThrustSample& c) { cmds.push(c); });
    state_buf.clear();
    meta.clear();
    state_in.take_all(state_buf, meta);
    for (std::size_t i = 0; i < state_buf.size(); ++i) {
      const stack::StateSample s = dds::from_msg(state_buf[i]);
      if (state_guard.check(s, meta[i], clock.now(), *ctx.log) != service::Input::kAccepted)
        continue;
      if (auto h = arming.hold_goal(s)) {
        h->seq = ++goal_seq;
        goal_out.write(dds::to_msg(*h, me));
        ctx.log->info("lockstep: hold goal {} at {:.3f} m until the thrusters are armed", h->id,
                      h->depth_m);
      }
      cmds.before_state(s.stamp_ns, seq);
      speed.on_state(s.stamp_ns, mono_ns());
      clock.on_state(s.stamp_ns);
      seq.on_state(s);
      // The next leg's goal is stamped with THIS state (the generator starts it at a fixed
      // stack time after it in lockstep: deterministic), not with a later one of the batch.
      if (seq.outcome() == stack::MissionSequencer::Outcome::Running) publish_goal();
    }
    cmds.after_states(clock.latest_state_ns(), seq);

    if (seq.outcome() != stack::MissionSequencer::Outcome::Running) break;
    publish_goal();
    if (published != 0 && !answered && mono_ns() - published_at > answer_bound) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "leg %zu: no answer from the trajectory generator for goal %u within %g s",
                    seq.leg() + 1, published, a.answer_timeout_s);
      outcome = "failed";
      failure = buf;
      break;
    }
    if (mono_ns() >= next_status) {
      std::printf("status: %s\n", seq.progress().c_str());
      std::fflush(stdout);
      next_status = std::max(next_status + status_period, mono_ns());
    }
  }

  int rc = 0;
  if (seq.outcome() == stack::MissionSequencer::Outcome::Completed) {
    outcome = "completed";
    std::printf("status: %s\nmission '%s' completed: %zu legs\n%s", seq.progress().c_str(),
                spec.name.c_str(), spec.legs.size(),
                stack::format_leg_table(legs, seq.reports()).c_str());
    std::fflush(stdout);
    ctx.log->info("mission completed");
  } else if (seq.outcome() == stack::MissionSequencer::Outcome::Failed) {
    outcome = "failed";
    failure = seq.failure();
  }
  if (outcome == "failed") {
    std::printf("status: mission failed: %s\n", failure.c_str());
    std::fflush(stdout);
    std::fprintf(stderr, "mission_planner: mission failed: %s\n", failure.c_str());
    rc = 3;
  } else if (outcome == "interrupted") {
    std::fprintf(stderr, "mission_planner: interrupted (at %s)\n", seq.progress().c_str());
    rc = 4;
  }
  if (speed.valid()) std::printf("speed: %s\n", speed.text().c_str());
  std::fflush(stdout);
  write_report(ctx, a, spec, &seq.reports(), id_base, outcome, failure, &state_guard, &speed,
               &sp_guard, &cmd_guard);
  return rc;
}

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) {
  uuv::Args a;
  return uuv::service::run(
      argc, argv, "mission_planner",
      [&](CLI::App& app) {
        app.add_option("--mission", a.mission, "mission YAML file (configs/missions/*.yaml)")
            ->required();
        app.add_option("--answer-timeout", a.answer_timeout_s,
                       "a goal with no status at all within this time fails the mission [s]")
            ->check(CLI::PositiveNumber);
        app.add_option("--status-period", a.status_period_s,
                       "period of the 'status: ' progress line [s]")
            ->check(CLI::PositiveNumber);
        app.add_option(
               "--arm-timeout", a.arm_timeout_s,
               "wait at most this long for uuv/thruster_status to say armed before the first goal; "
               "not armed by then fails the mission (exit 3) [s]; 0 = do not wait")
            ->check(CLI::NonNegativeNumber);
        app.add_option("--goal-id-base", a.goal_id_base,
                       "goal id of the first leg (default 0: derived from the clock, so a "
                       "long-running generator never confuses two runs)");
      },
      [&](uuv::service::Context& ctx) { return uuv::run_planner(ctx, a); },
      uuv::service::kReportOption);
}
