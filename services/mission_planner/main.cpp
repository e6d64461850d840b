// uuv_mission_planner — runs a mission file leg by leg: one DepthGoal at a time.
//
//   uuv_mission_planner [common options] --mission FILE [--report FILE] [--answer-timeout S]
//                       [--status-period S] [--goal-id-base N]
//
// A thin shell over uuv::stack::MissionSequencer: publishes the sequencer's current goal once
// whenever its id changes (DepthGoal is reliable + transient local: a generator that starts
// or restarts later still gets it), and feeds it the GoalStatus, VehicleState, DepthSetpoint
// and ThrustCommand of this vehicle. A leg is done when the generator reported REACHED and
// the vehicle came to rest within the tolerance and stayed there for the hold time.
// Goal stamps: the wall clock in realtime, the latest state stamp (0 before any) in lockstep.
//
// Output: "status: <progress>" on stdout every --status-period (uuv_launch shows these as a
// live line); at the end the per-leg table on stdout (completed) or the reason on stderr.
// Exit codes: 0 completed, 2 bad command line / mission file, 3 mission failed (a leg was
// rejected, aborted, not reached in time, or a goal got no answer within --answer-timeout),
// 4 interrupted (SIGINT/SIGTERM), 1 runtime failure. The --report JSON is written in every
// case: one object per leg plus outcome and failure.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uuv/config/mission_config.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/dds/service_io.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/service.hpp"

namespace uuv {
namespace {
using SteadyClock = std::chrono::steady_clock;

struct Args {
  std::string mission;
  std::string report;
  double answer_timeout_s = 30.0;
  double status_period_s = 0.5;
  std::uint32_t goal_id_base = 0;  ///< 0: derived from the clock
};

constexpr std::uint32_t kMaxLegs = 10'000;  // goal ids of one mission: base .. base + legs - 1

/// Goal ids of a run: a clock-derived base, so a long-running generator never mistakes a
/// new run's goal for a re-delivery of an old one with the same id (it ignores those).
std::uint32_t default_goal_id_base() {
  const auto t = static_cast<std::uint64_t>(service::wall_ns() / 100'000'000) +
                 static_cast<std::uint64_t>(getpid());
  return 1 + static_cast<std::uint32_t>(t % 400'000) * kMaxLegs;
}

/// Periodic-class endpoint options (see services/controller/main.cpp for the lockstep
/// deadline rule). This service only reads them.
/// The planner only watches the periodic streams (progress, leg reports): its readers drive no
/// failsafe, so they request no deadline (saves the per-sample deadline timer restarts).
dds::EndpointOptions monitor_reader(const service::Context& ctx) {
  dds::EndpointOptions o;
  o.deadline = dds::kNoDeadline;
  if (ctx.clock == service::Clock::Lockstep) o.qos = dds::QosClass::kPeriodicLockstep;
  return o;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x",
                        static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

struct Result {
  std::string outcome;  ///< completed | failed | interrupted | error
  std::string failure;
  double duration_s = 0;
};

void write_report(const std::string& path, const service::Context& ctx, const std::string& name,
                  const std::string& file, const std::vector<config::MissionLeg>& legs,
                  const std::vector<stack::LegReport>* reports, std::uint32_t id_base,
                  const Result& r) {
  if (path.empty()) return;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    ctx.log->error("cannot write the report {}", path);
    return;
  }
  std::fprintf(f, "{\n  \"service\": \"mission_planner\",\n  \"mission\": %s,\n  \"file\": %s,\n",
               json_string(name).c_str(), json_string(file).c_str());
  std::fprintf(f, "  \"clock\": \"%s\",\n  \"goal_id_base\": %u,\n",
               ctx.clock == service::Clock::Lockstep ? "lockstep" : "realtime", id_base);
  std::fprintf(f, "  \"outcome\": %s,\n  \"failure\": %s,\n  \"legs\": [",
               json_string(r.outcome).c_str(), json_string(r.failure).c_str());
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const stack::LegReport rep = reports ? (*reports)[i] : stack::LegReport{};
    std::fprintf(
        f,
        "%s\n    {\"leg\": %zu, \"goal_id\": %u, \"target_m\": %s, \"mode\": \"%s\", "
        "\"arrival_time_s\": %s, \"planned_s\": %s, \"actual_s\": %s, \"max_depth_err_m\": %s, "
        "\"u_min_n\": %s, \"u_max_n\": %s, \"energy_j\": %s, \"done\": %s}",
        i ? "," : "", i + 1, id_base + static_cast<std::uint32_t>(i),
        json_number(legs[i].depth_m).c_str(), stack::to_string(legs[i].mode),
        legs[i].mode == stack::GoalKind::TimedArrival ? json_number(legs[i].arrival_time_s).c_str()
                                                      : "null",
        json_number(rep.planned_s).c_str(), json_number(rep.actual_s).c_str(),
        json_number(rep.max_depth_err_m).c_str(), json_number(rep.u_min_n).c_str(),
        json_number(rep.u_max_n).c_str(), json_number(rep.energy_j).c_str(),
        rep.done ? "true" : "false");
  }
  std::fprintf(f, "%s],\n  \"duration_s\": %.6f,\n", legs.empty() ? "" : "\n  ", r.duration_s);
  std::fprintf(f, "  \"cpu_s\": %.6f,\n  \"rss_bytes\": %ld\n}\n", service::cpu_seconds(),
               service::resident_bytes());
  std::fclose(f);
}

void print_table(const std::vector<config::MissionLeg>& legs,
                 const std::vector<stack::LegReport>& reps) {
  auto num = [](double v, const char* fmt) {
    char b[32];
    if (!std::isfinite(v)) return std::string("-");
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  std::printf("%-4s %11s  %-14s %12s %11s %21s %18s %11s\n", "leg", "target [m]", "mode",
              "planned [s]", "actual [s]", "max |depth err| [mm]", "thrust range [N]",
              "energy [J]");
  double total_e = 0;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const auto& r = reps[i];
    const std::string range = std::isfinite(r.u_min_n) && std::isfinite(r.u_max_n)
                                  ? num(r.u_min_n, "%.1f") + " .. " + num(r.u_max_n, "%.1f")
                                  : "-";
    std::printf("%-4zu %11.2f  %-14s %12s %11s %21s %18s %11s\n", i + 1, legs[i].depth_m,
                stack::to_string(legs[i].mode), num(r.planned_s, "%.2f").c_str(),
                num(r.actual_s, "%.2f").c_str(), num(1e3 * r.max_depth_err_m, "%.1f").c_str(),
                range.c_str(), num(r.energy_j, "%.1f").c_str());
    total_e += r.energy_j;
  }
  std::printf("total energy %.1f J\n", total_e);
  std::fflush(stdout);
}

using dds::DataWakeup;

int run_planner(service::Context& ctx, const Args& a) {
  const auto started = SteadyClock::now();
  config::MissionSpec spec;
  const std::uint32_t id_base = a.goal_id_base != 0 ? a.goal_id_base : default_goal_id_base();
  try {
    spec = config::load_mission(a.mission);
  } catch (const config::ConfigError& e) {
    write_report(a.report, ctx, "", a.mission, {}, nullptr, id_base, {"error", e.what()});
    throw;  // service::run: message on stderr, exit code 2
  }
  if (spec.legs.size() > kMaxLegs) {
    const std::string why = a.mission + ": legs: at most 10000 legs per mission";
    std::fprintf(stderr, "mission_planner: %s\n", why.c_str());
    write_report(a.report, ctx, spec.name, spec.file, {}, nullptr, id_base, {"error", why});
    return 2;
  }
  const bool lockstep = ctx.clock == service::Clock::Lockstep;
  std::vector<stack::MissionLegSpec> legs(spec.legs.begin(), spec.legs.end());
  stack::MissionSequencer seq(legs, ctx.vehicle.energy, id_base);

  dds::Participant part(dds::ParticipantOptions{ctx.domain_id, ctx.profiles_file,
                                                std::string(dds::kParticipantProfile), ctx.name});
  dds::Publisher<msg::DepthGoal> goal_out(part);     // command_state
  dds::Subscriber<msg::GoalStatus> status_in(part);  // command_state
  DataWakeup wake;  // declared before the reader whose callback uses it
  dds::Subscriber<msg::VehicleState> state_in(part, monitor_reader(ctx),
                                              [&wake] { wake.notify(); });
  dds::Subscriber<msg::DepthSetpoint> sp_in(part, monitor_reader(ctx));
  dds::Subscriber<msg::ThrustCommand> cmd_in(part, monitor_reader(ctx));

  ctx.log->info("mission '{}' ({}): {} legs, goal ids {}..{}, {} clock", spec.name, spec.file,
                spec.legs.size(), id_base, id_base + spec.legs.size() - 1,
                lockstep ? "lockstep" : "realtime");

  const std::string& me = ctx.vehicle_id;
  const auto answer_bound = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(a.answer_timeout_s));
  const auto status_period = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(a.status_period_s));
  // Woken by every state (its inputs arrive at the control rate and the periodic readers
  // keep only a few samples per vehicle, so batching would lose setpoints).
  const auto wait_step = std::min<std::chrono::nanoseconds>(
      std::chrono::nanoseconds(ctx.deadline_ns()), std::chrono::milliseconds(50));
  stack::Nanos latest_stamp = 0;
  std::uint32_t published = 0;
  bool answered = false;
  std::uint64_t goal_seq = 0;
  SteadyClock::time_point published_at{}, next_status = SteadyClock::now();
  std::deque<stack::ThrustSample> pending_cmds;  // commands not yet matched to a processed state
  std::vector<msg::GoalStatus> st_buf;
  std::vector<msg::VehicleState> state_buf;
  std::vector<msg::DepthSetpoint> sp_buf;
  std::vector<msg::ThrustCommand> cmd_buf;
  st_buf.reserve(64);
  state_buf.reserve(512);
  sp_buf.reserve(512);
  cmd_buf.reserve(512);
  Result result;

  auto publish_goal = [&] {
    const stack::Nanos now = lockstep ? latest_stamp : service::wall_ns();
    std::optional<stack::Goal> g = seq.current_goal(now);
    if (!g || g->id == published) return;
    g->seq = ++goal_seq;
    goal_out.write(dds::to_msg(*g, me));
    published = g->id;
    answered = false;
    published_at = SteadyClock::now();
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
    if (dds::shutdown_requested()) {
      result = {"interrupted", "interrupted"};
      break;
    }
    wake.wait(wait_step);

    sp_buf.clear();
    sp_in.take_all(sp_buf);
    for (const auto& m : sp_buf)
      if (m.vehicle_id() == me) seq.on_setpoint(dds::from_msg(m));

    st_buf.clear();
    status_in.take_all(st_buf);
    for (const auto& m : st_buf) {
      if (m.vehicle_id() != me) continue;
      const stack::GoalStatusUpdate u = dds::from_msg(m);
      if (u.goal_id == published && published != 0) {
        if (!answered || u.state != stack::GoalState::Active)
          ctx.log->info("goal {}: {}{}{}", u.goal_id, stack::to_string(u.state),
                        u.reason.empty() ? "" : ": ", u.reason);
        answered = true;
      }
      seq.on_status(u);
    }

    cmd_buf.clear();
    cmd_in.take_all(cmd_buf);
    for (const auto& m : cmd_buf)
      if (m.vehicle_id() == me) pending_cmds.push_back(dds::from_msg(m));

    // States and commands interleaved in time: before state k the sequencer must see the
    // commands answering states < k (energy over k-1 -> k), after it the command for k.
    state_buf.clear();
    state_in.take_all(state_buf);
    for (const auto& m : state_buf) {
      if (m.vehicle_id() != me) continue;
      const stack::StateSample s = dds::from_msg(m);
      while (!pending_cmds.empty() && pending_cmds.front().state_stamp_ns < s.stamp_ns) {
        seq.on_command(pending_cmds.front().heave_force_n, pending_cmds.front().stamp_ns);
        pending_cmds.pop_front();
      }
      latest_stamp = s.stamp_ns;
      seq.on_state(s);
    }
    while (!pending_cmds.empty() &&
           (pending_cmds.front().state_stamp_ns <= latest_stamp || pending_cmds.size() > 64)) {
      seq.on_command(pending_cmds.front().heave_force_n, pending_cmds.front().stamp_ns);
      pending_cmds.pop_front();
    }

    if (seq.outcome() != stack::MissionSequencer::Outcome::Running) break;
    publish_goal();
    if (published != 0 && !answered && SteadyClock::now() - published_at > answer_bound) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "leg %zu: no answer from the trajectory generator for goal %u within %g s",
                    seq.leg() + 1, published, a.answer_timeout_s);
      result = {"failed", buf};
      break;
    }
    if (SteadyClock::now() >= next_status) {
      std::printf("status: %s\n", seq.progress().c_str());
      std::fflush(stdout);
      next_status += status_period;
      if (next_status < SteadyClock::now()) next_status = SteadyClock::now() + status_period;
    }
  }

  int rc = 0;
  if (seq.outcome() == stack::MissionSequencer::Outcome::Completed) {
    result = {"completed", ""};
    std::printf("status: %s\n", seq.progress().c_str());
    std::printf("mission '%s' completed: %zu legs\n", spec.name.c_str(), spec.legs.size());
    print_table(spec.legs, seq.reports());
    ctx.log->info("mission completed");
  } else if (seq.outcome() == stack::MissionSequencer::Outcome::Failed) {
    result = {"failed", seq.failure()};
  }
  if (result.outcome == "failed") {
    std::printf("status: mission failed: %s\n", result.failure.c_str());
    std::fflush(stdout);
    std::fprintf(stderr, "mission_planner: mission failed: %s\n", result.failure.c_str());
    rc = 3;
  } else if (result.outcome == "interrupted") {
    std::fprintf(stderr, "mission_planner: interrupted (at %s)\n", seq.progress().c_str());
    rc = 4;
  }
  result.duration_s = std::chrono::duration<double>(SteadyClock::now() - started).count();
  write_report(a.report, ctx, spec.name, spec.file, spec.legs, &seq.reports(), id_base, result);
  return rc;
}

int entry(int argc, char** argv) {
  Args a;
  return service::run(
      argc, argv, "mission_planner",
      [&](CLI::App& app) {
        app.add_option("--mission", a.mission, "mission YAML file (configs/missions/*.yaml)")
            ->required();
        app.add_option("--report", a.report,
                       "JSON report (legs, outcome, failure), written in every case");
        app.add_option("--answer-timeout", a.answer_timeout_s,
                       "a goal with no status at all within this time fails the mission [s]")
            ->check(CLI::PositiveNumber);
        app.add_option("--status-period", a.status_period_s,
                       "period of the 'status: ' progress line [s]")
            ->check(CLI::PositiveNumber);
        app.add_option("--goal-id-base", a.goal_id_base,
                       "goal id of the first leg (default 0: derived from the clock, so a "
                       "long-running generator never confuses two runs)");
      },
      [&](service::Context& ctx) { return run_planner(ctx, a); });
}

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) { return uuv::entry(argc, argv); }
