// uuv_cyclone_client — a foreign DDS program (Eclipse Cyclone DDS 0.10, C API) that drives the
// Fast DDS stack over the wire: it sends one DepthGoal, watches GoalStatus until REACHED, and
// reads VehicleState and ThrustCommand samples. Its types come from the project's idl/ via
// Cyclone's idlc; topic names, type names (uuv::msg::X), the key (vehicle_id) and QoS are the
// stack's wire contract (README "Topics and QoS"), written here literally on purpose.
//
//   uuv_cyclone_client --domain N --vehicle-id ID [--depth 2] [--mode time-optimal]
//                      [--goal-id N] [--match-timeout 20] [--timeout 60] [--min-samples 20]
//                      [--output FILE]
//
// Prints one JSON summary on stdout (and to --output). Exit codes: 0 goal REACHED and at least
// --min-samples finite VehicleState and ThrustCommand samples of this vehicle; 1 anything else
// (no match, goal REJECTED / ABORTED, timeout, too few or non-finite samples: "error" says
// which); 2 bad command line or DDS entity creation failure.
// The goal is stamped with the wall clock (CLOCK_REALTIME), as uuv_goal does in realtime runs.
// Set CYCLONEDDS_URI for the network (tests/interop/interop.py writes one; README).
#include <dds/dds.h>
#include <dds/version.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "DepthGoal.h"
#include "GoalStatus.h"
#include "ThrustCommand.h"
#include "VehicleState.h"

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

// The wire contract (services/dds/include/uuv/dds/topics.hpp): topic names.
constexpr const char* kGoalTopic = "uuv/depth_goal";
constexpr const char* kStatusTopic = "uuv/goal_status";
constexpr const char* kStateTopic = "uuv/vehicle_state";
constexpr const char* kCommandTopic = "uuv/thrust_command";

const char* goal_state_name(uuv_msg_GoalState s) {
  switch (s) {
    case uuv_msg_ACCEPTED:
      return "ACCEPTED";
    case uuv_msg_REJECTED:
      return "REJECTED";
    case uuv_msg_ACTIVE:
      return "ACTIVE";
    case uuv_msg_REACHED:
      return "REACHED";
    case uuv_msg_ABORTED:
      return "ABORTED";
  }
  return "UNKNOWN";
}

const char* controller_mode_name(uuv_msg_ControllerMode m) {
  switch (m) {
    case uuv_msg_IDLE:
      return "IDLE";
    case uuv_msg_TRACKING:
      return "TRACKING";
    case uuv_msg_HOLD:
      return "HOLD";
    case uuv_msg_FAILSAFE_NO_STATE:
      return "FAILSAFE_NO_STATE";
    case uuv_msg_FAILSAFE_NO_SETPOINT:
      return "FAILSAFE_NO_SETPOINT";
  }
  return "UNKNOWN";
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& x : v) out += " " + x;
  return v.empty() ? " none" : out;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

double since_s(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Owns a dds_qos_t.
struct Qos {
  dds_qos_t* q = dds_create_qos();
  Qos() = default;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  ~Qos() { dds_delete_qos(q); }
};

/// QoS class command_state (configs/dds/profiles.xml): RELIABLE, TRANSIENT_LOCAL, keep last.
void command_state(dds_qos_t* q, int32_t depth) {
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
}

/// A monitoring reader of a periodic topic: BEST_EFFORT (matches the stack's best-effort
/// writers and the reliable lockstep ones), VOLATILE, no deadline requested.
void periodic_monitor(dds_qos_t* q) {
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 64);
}

/// XCDR1 only: the stack's wire (idl/Common.idl). A writer announcing XCDR2 would not match.
void xcdr1(dds_qos_t* q) {
  const dds_data_representation_id_t r[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(q, 1, r);
}

struct StreamStats {
  std::uint64_t samples = 0;        ///< valid samples of this vehicle
  std::uint64_t other_vehicle = 0;  ///< valid samples with another vehicle_id
  std::uint64_t non_finite = 0;     ///< samples of this vehicle with a NaN/inf field
  std::uint64_t first_seq = 0, last_seq = 0;
  json to_json() const {
    return {{"samples", samples},
            {"other_vehicle", other_vehicle},
            {"non_finite", non_finite},
            {"first_seq", first_seq},
            {"last_seq", last_seq}};
  }
  void count_seq(std::uint64_t seq) {
    if (samples == 1) first_seq = seq;
    last_seq = seq;
  }
};

bool finite_state(const uuv_msg_VehicleState& s) {
  bool ok =
      std::isfinite(s.depth_m) && std::isfinite(s.velocity_mps) && std::isfinite(s.accel_mps2);
  for (double v : s.pose_m_rad) ok = ok && std::isfinite(v);
  for (double v : s.twist_mps_rps) ok = ok && std::isfinite(v);
  return ok;
}

bool finite_command(const uuv_msg_ThrustCommand& c) {
  return std::isfinite(c.heave_force_n) && std::isfinite(c.s_mps);
}

/// Takes every available sample of reader `r` into `buf` and calls f(sample) for valid ones.
template <class T, class F>
dds_return_t take_all(dds_entity_t r, std::vector<T>& buf, F&& f) {
  std::vector<void*> ptrs(buf.size());
  std::vector<dds_sample_info_t> infos(buf.size());
  for (;;) {
    for (std::size_t i = 0; i < buf.size(); ++i) ptrs[i] = &buf[i];
    const dds_return_t n =
        dds_take(r, ptrs.data(), infos.data(), buf.size(), static_cast<uint32_t>(buf.size()));
    if (n < 0) return n;
    for (dds_return_t i = 0; i < n; ++i)
      if (infos[static_cast<std::size_t>(i)].valid_data) f(buf[static_cast<std::size_t>(i)]);
    if (static_cast<std::size_t>(n) < buf.size()) return 0;
  }
}

struct Options {
  uint32_t domain = 0;
  std::string vehicle_id;
  double depth_m = 2.0;
  std::string mode = "time-optimal";
  double arrival_time_s = 0;
  uint32_t goal_id = 0;
  double match_timeout_s = 20;
  double timeout_s = 60;
  uint64_t min_samples = 20;
  std::string output;
};

int run(const Options& o) {
  const auto t0 = Clock::now();
  json out = {{"client", "uuv_cyclone_client"},
              {"cyclone_version", DDS_VERSION},
              {"domain", o.domain},
              {"vehicle_id", o.vehicle_id}};
  std::string error;

  const dds_entity_t pp = dds_create_participant(o.domain, nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "uuv_cyclone_client: dds_create_participant(domain %u): %s\n", o.domain,
                 dds_strretcode(pp));
    return 2;
  }
  // Everything below is owned by pp: dds_delete(pp) at the end deletes it all.
  const dds_entity_t goal_topic =
      dds_create_topic(pp, &uuv_msg_DepthGoal_desc, kGoalTopic, nullptr, nullptr);
  const dds_entity_t status_topic =
      dds_create_topic(pp, &uuv_msg_GoalStatus_desc, kStatusTopic, nullptr, nullptr);
  const dds_entity_t state_topic =
      dds_create_topic(pp, &uuv_msg_VehicleState_desc, kStateTopic, nullptr, nullptr);
  const dds_entity_t cmd_topic =
      dds_create_topic(pp, &uuv_msg_ThrustCommand_desc, kCommandTopic, nullptr, nullptr);
  Qos wq, sq, pq;
  command_state(wq.q, 1);
  command_state(sq.q, 8);
  periodic_monitor(pq.q);
  xcdr1(wq.q);
  xcdr1(sq.q);
  xcdr1(pq.q);
  const dds_entity_t goal_w = dds_create_writer(pp, goal_topic, wq.q, nullptr);
  const dds_entity_t status_r = dds_create_reader(pp, status_topic, sq.q, nullptr);
  const dds_entity_t state_r = dds_create_reader(pp, state_topic, pq.q, nullptr);
  Qos cq;  // thrust commands: EXCLUSIVE ownership like the stack's (else no match)
  periodic_monitor(cq.q);
  xcdr1(cq.q);
  dds_qset_ownership(cq.q, DDS_OWNERSHIP_EXCLUSIVE);
  const dds_entity_t cmd_r = dds_create_reader(pp, cmd_topic, cq.q, nullptr);
  for (dds_entity_t e :
       {goal_topic, status_topic, state_topic, cmd_topic, goal_w, status_r, state_r, cmd_r}) {
    if (e < 0) {
      std::fprintf(stderr, "uuv_cyclone_client: cannot create a DDS entity: %s\n",
                   dds_strretcode(e));
      dds_delete(pp);
      return 2;
    }
  }
  const dds_entity_t ws = dds_create_waitset(pp);
  for (dds_entity_t r : {status_r, state_r, cmd_r}) {
    dds_set_status_mask(r, DDS_DATA_AVAILABLE_STATUS);
    dds_waitset_attach(ws, r, r);
  }

  // 1. Match: the generator's goal reader and its status writer.
  dds_publication_matched_status_t goal_m{};
  dds_subscription_matched_status_t status_m{}, state_m{}, cmd_m{};
  const auto match_end = t0 + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(o.match_timeout_s));
  auto refresh_matches = [&] {
    dds_get_publication_matched_status(goal_w, &goal_m);
    dds_get_subscription_matched_status(status_r, &status_m);
    dds_get_subscription_matched_status(state_r, &state_m);
    dds_get_subscription_matched_status(cmd_r, &cmd_m);
  };
  refresh_matches();
  while (!g_stop && (goal_m.current_count == 0 || status_m.current_count == 0) &&
         Clock::now() < match_end) {
    dds_sleepfor(DDS_MSECS(20));
    refresh_matches();
  }
  const double match_s = since_s(t0);
  out["match_s"] = match_s;

  // 2. Goal.
  uuv_msg_DepthGoal goal{};
  std::snprintf(goal.vehicle_id, sizeof goal.vehicle_id, "%s", o.vehicle_id.c_str());
  goal.stamp_ns = wall_ns();
  goal.seq = 1;
  goal.goal_id = o.goal_id != 0
                     ? o.goal_id
                     : static_cast<uint32_t>((goal.stamp_ns / 1'000'000) % 0x7fffffff) + 1'000'000u;
  goal.depth_m = o.depth_m;
  goal.mode = o.mode == "energy-saving" ? uuv_msg_ENERGY_SAVING
              : o.mode == "timed"       ? uuv_msg_TIMED_ARRIVAL
                                        : uuv_msg_TIME_OPTIMAL;
  goal.arrival_time_s = o.arrival_time_s;
  json jgoal = {{"goal_id", goal.goal_id}, {"depth_m", goal.depth_m}, {"mode", o.mode}};
  std::vector<std::string> seen_states;
  std::string final_state, reason;
  double reached_s = -1;
  StreamStats states, cmds;
  double last_depth = NAN, max_abs_force = 0;
  std::vector<std::string> cmd_modes;

  if (goal_m.current_count == 0 || status_m.current_count == 0) {
    error = "no match within " + seconds(o.match_timeout_s) + ": depth_goal readers " +
            std::to_string(goal_m.current_count) + ", goal_status writers " +
            std::to_string(status_m.current_count) +
            " (is the trajectory generator running on this domain? a Cyclone trace "
            "<Tracing><Verbosity>finest</Verbosity> in CYCLONEDDS_URI says why an endpoint "
            "was not matched)";
  } else if (const dds_return_t rc = dds_write(goal_w, &goal); rc < 0) {
    error = std::string("dds_write(DepthGoal): ") + dds_strretcode(rc);
  }

  // 3. Watch status, states and commands.
  const auto end =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout_s));
  std::vector<uuv_msg_GoalStatus> sbuf(16);
  std::vector<uuv_msg_VehicleState> vbuf(64);
  std::vector<uuv_msg_ThrustCommand> cbuf(64);
  auto done = [&] {
    return !error.empty() || (final_state == "REACHED" && states.samples >= o.min_samples &&
                              cmds.samples >= o.min_samples);
  };
  while (!g_stop && !done() && Clock::now() < end) {
    dds_waitset_wait(ws, nullptr, 0, DDS_MSECS(100));
    take_all(status_r, sbuf, [&](const uuv_msg_GoalStatus& s) {
      if (std::strcmp(s.vehicle_id, goal.vehicle_id) != 0 || s.goal_id != goal.goal_id) return;
      if (!final_state.empty()) return;  // REACHED already (a later status does not undo it)
      const std::string name = goal_state_name(s.state);
      if (seen_states.empty() || seen_states.back() != name) seen_states.push_back(name);
      jgoal["target_depth_m"] = s.target_depth_m;
      if (s.state == uuv_msg_REACHED) {
        final_state = name;
        reached_s = since_s(t0);
      } else if (s.state == uuv_msg_REJECTED || s.state == uuv_msg_ABORTED) {
        final_state = name;
        reason = s.reason;
        error = "goal " + std::to_string(goal.goal_id) + " " + name + ": " + reason;
      }
    });
    take_all(state_r, vbuf, [&](const uuv_msg_VehicleState& s) {
      if (std::strcmp(s.vehicle_id, goal.vehicle_id) != 0) {
        ++states.other_vehicle;
        return;
      }
      ++states.samples;
      states.count_seq(s.seq);
      if (!finite_state(s)) ++states.non_finite;
      last_depth = s.depth_m;
    });
    take_all(cmd_r, cbuf, [&](const uuv_msg_ThrustCommand& c) {
      if (std::strcmp(c.vehicle_id, goal.vehicle_id) != 0) {
        ++cmds.other_vehicle;
        return;
      }
      ++cmds.samples;
      cmds.count_seq(c.seq);
      if (!finite_command(c))
        ++cmds.non_finite;
      else
        max_abs_force = std::max(max_abs_force, std::fabs(c.heave_force_n));
      const std::string m = controller_mode_name(c.mode);
      if (cmd_modes.empty() || cmd_modes.back() != m) cmd_modes.push_back(m);
    });
  }
  refresh_matches();

  if (error.empty()) {
    if (g_stop)
      error = "stopped by a signal";
    else if (final_state != "REACHED")
      error = "goal " + std::to_string(goal.goal_id) + " not REACHED within " +
              seconds(o.timeout_s) + " (statuses seen:" + joined(seen_states) + ")";
    else if (states.samples < o.min_samples || cmds.samples < o.min_samples)
      error = "too few samples of vehicle '" + o.vehicle_id + "': vehicle_state " +
              std::to_string(states.samples) + ", thrust_command " + std::to_string(cmds.samples) +
              " (need " + std::to_string(o.min_samples) + ")";
    else if (states.non_finite > 0 || cmds.non_finite > 0)
      error = "non-finite samples: vehicle_state " + std::to_string(states.non_finite) +
              ", thrust_command " + std::to_string(cmds.non_finite);
  }

  jgoal["states_seen"] = seen_states;
  jgoal["final_state"] = final_state;
  jgoal["reason"] = reason;
  jgoal["reached_s"] = reached_s;
  out["goal"] = jgoal;
  out["matched"] = {{"depth_goal_readers", goal_m.current_count},
                    {"goal_status_writers", status_m.current_count},
                    {"vehicle_state_writers", state_m.current_count},
                    {"thrust_command_writers", cmd_m.current_count}};
  json js = states.to_json();
  js["last_depth_m"] = std::isfinite(last_depth) ? json(last_depth) : json(nullptr);
  out["vehicle_state"] = js;
  json jc = cmds.to_json();
  jc["max_abs_heave_force_n"] = max_abs_force;
  jc["modes_seen"] = cmd_modes;
  out["thrust_command"] = jc;
  out["duration_s"] = since_s(t0);
  out["ok"] = error.empty();
  out["error"] = error;

  dds_delete(pp);
  const std::string text = out.dump(2);
  std::cout << text << std::endl;
  if (!o.output.empty()) {
    std::ofstream f(o.output);
    f << text << '\n';
    if (!f) {
      std::fprintf(stderr, "uuv_cyclone_client: cannot write %s\n", o.output.c_str());
      return 1;
    }
  }
  if (!error.empty()) std::fprintf(stderr, "uuv_cyclone_client: %s\n", error.c_str());
  return error.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"uuv_cyclone_client: drive the uuv stack from Cyclone DDS (goal -> REACHED)"};
  app.add_option("--domain", o.domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  app.add_option("--vehicle-id", o.vehicle_id, "vehicle id (the key), 1..32 characters")
      ->required()
      ->check([](const std::string& v) {
        return v.empty() || v.size() > 32 ? std::string("must be 1..32 characters") : std::string();
      });
  app.add_option("--depth", o.depth_m, "target depth [m], positive down");
  app.add_option("--mode", o.mode)
      ->check(CLI::IsMember({"time-optimal", "energy-saving", "timed"}));
  app.add_option("--arrival-time", o.arrival_time_s, "timed mode: duration to arrival [s]");
  app.add_option("--goal-id", o.goal_id, "goal id (default: time based)")
      ->check(CLI::Range(1u, 0xffffffffu));
  app.add_option("--match-timeout", o.match_timeout_s,
                 "wait this long for the stack's goal endpoints [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--timeout", o.timeout_s, "give up after this long in total [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--min-samples", o.min_samples, "VehicleState and ThrustCommand samples needed");
  app.add_option("--output", o.output, "also write the JSON summary to this file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return run(o);
}
