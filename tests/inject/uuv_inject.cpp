// uuv_inject — a hostile second writer for the trust-boundary acceptance test.
//
// Publishes on uuv/vehicle_state, uuv/thrust_command and uuv/depth_setpoint with the
// vehicle's id, interleaved with the real stream: NaN, +-inf, +-1e9, 1e308, -5000 m, values
// just outside the vehicle's envelope, stale (time-travelling) and future stamps, replayed
// seq numbers, plausible-but-wrong depths (jumps of 0.5..3 m off the real track), and valid
// echoes of the real samples (so its own writer has an accepted history for the replay /
// time-travel kinds to regress from; "stale" goes out through a second writer without
// history, so the guard judges its stamp and not its order). Seeded and configurable; it also
// WATCHES the real stream (samples of other writers only): every thrust command of the real
// controller (count, non-finite, outside thrust.limits, min/max) and every GoalStatus (REACHED
// ids), and writes both, with what it sent (counts per topic and kind), to --report as JSON.
//
//   uuv_inject --domain N --vehicle-id ID --vehicle FILE [--profiles XML] [--seed S]
//              [--rate HZ] [--duration S] [--topics state,command,setpoint]
//              [--kinds nan,inf,...] [--wait-real S] [--report FILE]
//
// Exit: 0 after --duration (or SIGINT/SIGTERM), 1 on a configuration error, 2 if no real
// sample of an injected topic was seen within --wait-real seconds (nothing to interleave).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "uuv/config/vehicle_config.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/guard/input_guard.hpp"

using namespace uuv;
namespace udds = uuv::dds;
using Nanos = std::int64_t;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

Nanos wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

const std::vector<std::string> kAllKinds = {"nan",    "inf",  "ninf",  "big",         "huge",
                                            "deep",   "over", "stale", "time_travel", "future",
                                            "replay", "jump", "echo"};
// Kinds that are not sent on a topic by default: a plausible-but-wrong command or setpoint
// cannot be told from a real one by an input guard (it would need ownership of the topic), so
// "jump" is a state-only kind (the innovation gate).
// A plan is a decision, not a stream: seq and stamp rules do not apply to it, so it gets the
// value kinds, "future" (a decision time still to come) and "echo".
bool applies(const std::string& topic, const std::string& kind) {
  if (topic == "plan")
    return kind != "jump" && kind != "stale" && kind != "time_travel" && kind != "replay";
  return !(kind == "jump" && topic != "state");
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool same_prefix(const eprosima::fastrtps::rtps::GUID_t& g,
                 const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
  return g.guidPrefix == p;
}

/// Latest sample of other writers (the real stream) on one topic.
template <class Msg>
struct Watch {
  udds::Subscriber<Msg> sub;
  std::optional<Msg> latest;
  std::uint64_t count = 0;
  explicit Watch(udds::Participant& p) : sub(p, monitor()) {}
  static udds::EndpointOptions monitor() {
    udds::EndpointOptions o;
    o.deadline = udds::kNoDeadline;
    return o;
  }
  /// Takes everything; `f` sees each foreign sample of our vehicle.
  template <class F>
  void poll(const eprosima::fastrtps::rtps::GuidPrefix_t& self, const std::string& vehicle, F&& f) {
    Msg m;
    eprosima::fastdds::dds::SampleInfo info;
    while (sub.native()->take_next_sample(&m, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (same_prefix(info.sample_identity.writer_guid(), self)) continue;
      if (udds::vehicle_of(m) != vehicle) continue;
      latest = m;
      ++count;
      f(m);
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "uuv_inject: hostile second writer of vehicle_state / thrust_command / depth_setpoint / "
      "depth_plan"};
  std::uint32_t domain = 0;
  std::string vehicle_id = "e2e-1", vehicle_file, profiles, report_path,
              topics_s = "state,command,setpoint";
  std::string kinds_s;
  std::uint64_t seed = 1;
  double rate_hz = 20.0, duration_s = 10.0, wait_real_s = 30.0, deadline_s = 0.001;
  app.add_option("--domain", domain, "DDS domain id")->required();
  app.add_option("--vehicle-id", vehicle_id, "the vehicle's id (the key of the samples)");
  app.add_option("--vehicle", vehicle_file, "vehicle YAML (thrust limits, envelope)")->required();
  app.add_option("--profiles", profiles,
                 "Fast DDS XML profiles (default: $FASTRTPS_DEFAULT_PROFILES_FILE)");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--rate", rate_hz, "injected samples per second PER TOPIC")
      ->check(CLI::Range(0.1, 1000.0));
  app.add_option("--duration", duration_s, "seconds of injection after the first real sample")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--topics", topics_s, "comma list of: state, command, setpoint, plan");
  app.add_option("--kinds", kinds_s, "comma list of kinds (default: all that apply to a topic)");
  app.add_option("--wait-real", wait_real_s,
                 "seconds to wait for the real stream before injecting");
  app.add_option("--deadline", deadline_s, "offered deadline of the writers [s] (<= any reader's)");
  app.add_option("--report", report_path, "JSON file: what was sent, what the real stream did");
  CLI11_PARSE(app, argc, argv);

  const std::vector<std::string> topics = split(topics_s);
  for (const auto& t : topics) {
    if (t != "state" && t != "command" && t != "setpoint" && t != "plan") {
      std::cerr << "uuv_inject: --topics: unknown topic '" << t
                << "' (state, command, setpoint, plan)\n";
      return 1;
    }
  }
  std::vector<std::string> kinds = kinds_s.empty() ? kAllKinds : split(kinds_s);
  for (const auto& k : kinds) {
    if (std::find(kAllKinds.begin(), kAllKinds.end(), k) == kAllKinds.end()) {
      std::cerr << "uuv_inject: --kinds: unknown kind '" << k << "'\n";
      return 1;
    }
  }
  core::VehicleParams v;
  try {
    v = config::load_vehicle(vehicle_file);
  } catch (const std::exception& e) {
    std::cerr << "uuv_inject: " << e.what() << "\n";
    return 1;
  }
  const guard::Envelope env = guard::Envelope::from_vehicle(v);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  udds::ParticipantOptions po;
  po.domain_id = domain;
  po.profiles_file = profiles;
  po.name = "uuv_inject";
  std::optional<udds::Participant> part;
  try {
    part.emplace(po);
  } catch (const std::exception& e) {
    std::cerr << "uuv_inject: " << e.what() << "\n";
    return 1;
  }
  const auto self = part->native()->guid().guidPrefix;
  udds::EndpointOptions wo;
  wo.deadline = std::chrono::nanoseconds(static_cast<std::int64_t>(deadline_s * 1e9));
  udds::Publisher<msg::VehicleState> pub_state(*part, wo);
  udds::Publisher<msg::ThrustCommand> pub_cmd(*part, wo);
  udds::Publisher<msg::DepthSetpoint> pub_sp(*part, wo);
  udds::Publisher<msg::DepthPlan> pub_plan(*part);
  // A second writer per topic sends only the "stale" kind: a writer with an accepted history
  // (the echoes above) would see its old stamps rejected as time travel (sequence) first.
  udds::Publisher<msg::VehicleState> pub_state_old(*part, wo);
  udds::Publisher<msg::ThrustCommand> pub_cmd_old(*part, wo);
  udds::Publisher<msg::DepthSetpoint> pub_sp_old(*part, wo);
  Watch<msg::VehicleState> w_state(*part);
  Watch<msg::ThrustCommand> w_cmd(*part);
  Watch<msg::DepthSetpoint> w_sp(*part);
  Watch<msg::DepthPlan> w_plan(*part);
  Watch<msg::GoalStatus> w_status(*part);

  // What the real stream did.
  struct CommandStats {
    std::uint64_t count = 0, non_finite = 0, out_of_limits = 0;
    double min = std::numeric_limits<double>::infinity(),
           max = -std::numeric_limits<double>::infinity();
  } cs;
  std::map<std::string, std::uint64_t> command_modes;          // controller mode -> commands
  std::map<std::uint32_t, std::set<std::string>> goal_states;  // goal id -> states seen
  std::set<std::uint32_t> reached;
  auto poll_all = [&]() {
    w_state.poll(self, vehicle_id, [](const msg::VehicleState&) {});
    w_sp.poll(self, vehicle_id, [](const msg::DepthSetpoint&) {});
    w_plan.poll(self, vehicle_id, [](const msg::DepthPlan&) {});
    w_cmd.poll(self, vehicle_id, [&](const msg::ThrustCommand& m) {
      ++cs.count;
      ++command_modes[stack::to_string(udds::from_msg(m.mode()))];
      const double u = m.heave_force_n();
      if (!std::isfinite(u)) {
        ++cs.non_finite;
        return;
      }
      if (u < v.limits.low_n || u > v.limits.high_n) ++cs.out_of_limits;
      cs.min = std::min(cs.min, u);
      cs.max = std::max(cs.max, u);
    });
    w_status.poll(self, vehicle_id, [&](const msg::GoalStatus& m) {
      const auto u = udds::from_msg(m);
      goal_states[u.goal_id].insert(stack::to_string(u.state));
      if (u.state == stack::GoalState::Reached) reached.insert(u.goal_id);
    });
  };

  // Wait for the real stream of every injected topic.
  const auto wait_end =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_real_s);
  auto have_all = [&]() {
    for (const auto& t : topics) {
      if (t == "state" && !w_state.latest) return false;
      if (t == "command" && !w_cmd.latest) return false;
      if (t == "setpoint" && !w_sp.latest) return false;
      if (t == "plan" && !w_plan.latest) return false;
    }
    return true;
  };
  while (!g_stop && !have_all() && std::chrono::steady_clock::now() < wait_end) {
    poll_all();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!have_all()) {
    std::cerr << "uuv_inject: no real sample of every injected topic within " << wait_real_s
              << " s\n";
    return 2;
  }
  std::printf(
      "uuv_inject: real stream seen, injecting %s at %g Hz per topic for %g s (seed %llu)\n",
      topics_s.c_str(), rate_hz, duration_s, static_cast<unsigned long long>(seed));
  std::fflush(stdout);

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * U(rng); };
  auto sign = [&]() { return U(rng) < 0.5 ? -1.0 : 1.0; };
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  std::map<std::string, std::map<std::string, std::uint64_t>> sent;
  std::map<std::string, std::uint64_t> own_seq;
  std::map<std::string, Nanos> own_stamp;         // latest valid (echo) stamp sent per topic
  std::map<std::string, std::uint64_t> echo_seq;  // seq of the latest valid (echo) sample

  // The value of a corruption kind for one double field ("" = not a value kind).
  auto bad_value = [&](const std::string& kind, double range_hi,
                       double nominal) -> std::optional<double> {
    if (kind == "nan") return nan;
    if (kind == "inf") return inf;
    if (kind == "ninf") return -inf;
    if (kind == "big") return sign() * 1e9;
    if (kind == "huge") return 1e308;
    if (kind == "deep") return -5000.0;
    if (kind == "over") return (nominal >= 0 ? 1.0 : -1.0) * range_hi * uniform(1.01, 3.0);
    return std::nullopt;
  };
  // Seq and stamp of a sample of `topic` of `kind`; the real sample's stamp is `real_stamp`.
  auto order = [&](const std::string& topic, const std::string& kind, Nanos stamp) {
    std::uint64_t& seq = own_seq[topic];
    if (kind == "replay") {  // a duplicate or regression of our last valid sample's seq
      const std::uint64_t last = echo_seq.count(topic) ? echo_seq[topic] : 1;
      const auto back = static_cast<std::uint64_t>(uniform(0.0, 5.99));
      return std::pair<std::uint64_t, Nanos>{last > back ? last - back : 0, stamp};
    }
    ++seq;
    if (kind == "echo") echo_seq[topic] = seq;
    if (kind == "stale") stamp -= static_cast<Nanos>(uniform(1.0, 1000.0) * 1e9);
    if (kind == "future") stamp += static_cast<Nanos>(uniform(1.0, 1e6) * 1e9);
    if (kind == "time_travel") {
      const Nanos last = own_stamp.count(topic) ? own_stamp[topic] : stamp;
      stamp = std::min(stamp, last) - static_cast<Nanos>(uniform(0.05, 0.3) * 1e9);
    }
    return std::pair<std::uint64_t, Nanos>{seq, stamp};
  };

  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto t_start = std::chrono::steady_clock::now();
  const auto t_end = t_start + std::chrono::duration<double>(duration_s);
  auto next = t_start;
  std::uint64_t write_failures = 0;
  while (!g_stop && std::chrono::steady_clock::now() < t_end) {
    // Random phase inside each period, so the injected samples interleave with the real ones.
    const auto at =
        next + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * U(rng));
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    while (!g_stop && std::chrono::steady_clock::now() < at) {
      poll_all();
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    poll_all();
    for (const auto& topic : topics) {
      std::vector<std::string> ks;
      for (const auto& k : kinds)
        if (applies(topic, k)) ks.push_back(k);
      if (ks.empty()) continue;
      const std::string kind =
          ks[static_cast<std::size_t>(U(rng) * static_cast<double>(ks.size())) % ks.size()];
      const Nanos now = wall_ns();
      bool ok = true;
      if (topic == "state") {
        stack::StateSample s = udds::from_msg(*w_state.latest);
        const auto [seq, stamp] = order(topic, kind, now);
        s.seq = seq;
        s.stamp_ns = stamp;
        if (auto bad = bad_value(kind, kind == "over" ? env.max_speed_mps : 0.0, s.velocity_mps)) {
          if (kind == "over") {
            s.velocity_mps = *bad;
          } else if (U(rng) < 0.7) {
            s.depth_m = *bad;
          } else if (U(rng) < 0.5) {
            s.velocity_mps = *bad;
          } else {
            s.accel_mps2 = *bad;
          }
        } else if (kind == "jump") {
          const double j = uniform(0.5, 3.0);
          s.depth_m += (s.depth_m - j < env.min_depth_m + 0.1) ? j : sign() * j;
        }
        if (kind == "echo") own_stamp[topic] = std::max(own_stamp[topic], s.stamp_ns);
        ok = (kind == "stale" ? pub_state_old : pub_state).write(udds::to_msg(s, vehicle_id));
      } else if (topic == "command") {
        stack::ThrustSample c = udds::from_msg(*w_cmd.latest);
        const auto [seq, stamp] = order(topic, kind, now);
        c.seq = seq;
        c.stamp_ns = stamp;
        const double hi = std::max(std::fabs(v.limits.low_n), std::fabs(v.limits.high_n));
        if (auto bad = bad_value(kind, hi, sign())) c.heave_force_n = *bad;
        if (kind == "echo") own_stamp[topic] = std::max(own_stamp[topic], c.stamp_ns);
        ok = (kind == "stale" ? pub_cmd_old : pub_cmd).write(udds::to_msg(c, vehicle_id));
      } else if (topic == "plan") {
        msg::DepthPlan p = *w_plan.latest;  // the real decision, corrupted in one value
        p.seq(++own_seq[topic]);
        msg::PlanPiece& piece = p.pieces().back();
        msg::PlanArc& arc = piece.arcs()[static_cast<std::size_t>(
                                             U(rng) * static_cast<double>(piece.arcs().size())) %
                                         piece.arcs().size()];
        const double hi = std::max(std::fabs(v.limits.low_n), std::fabs(v.limits.high_n));
        if (kind == "over") {
          arc.thrust_n(sign() * hi * uniform(1.01, 3.0));
        } else if (kind == "deep") {
          piece.target_depth_m(-5000.0);
        } else if (auto bad = bad_value(kind, 0.0, 0.0)) {
          if (U(rng) < 0.5) {
            arc.z_start_m(*bad);
          } else {
            arc.thrust_n(*bad);
          }
        } else if (kind == "future") {
          p.decided_at_ns(p.decided_at_ns() + static_cast<Nanos>(uniform(1.0, 1e6) * 1e9));
        }
        ok = pub_plan.write(p);
      } else {
        stack::SetpointSample p = udds::from_msg(*w_sp.latest);
        const Nanos ahead = p.stamp_ns - now;  // keep the real lead for the valid kinds
        const auto [seq, stamp] = order(topic, kind, now + std::max<Nanos>(ahead, 0));
        p.seq = seq;
        const Nanos validity = p.valid_until_ns - p.stamp_ns;
        p.stamp_ns = stamp;
        p.valid_until_ns = stamp + (validity > 0 ? validity : 0);
        if (auto bad =
                bad_value(kind, kind == "over" ? env.max_speed_mps : 0.0, p.sp.velocity_mps)) {
          if (kind == "over") {
            p.sp.velocity_mps = *bad;
          } else if (U(rng) < 0.7) {
            p.sp.depth_m = *bad;
          } else {
            p.sp.thrust_n = *bad;
          }
        }
        if (kind == "echo") own_stamp[topic] = std::max(own_stamp[topic], p.stamp_ns);
        ok = (kind == "stale" ? pub_sp_old : pub_sp).write(udds::to_msg(p, vehicle_id));
      }
      if (ok) {
        ++sent[topic][kind];
      } else {
        ++write_failures;
      }
    }
  }
  // Keep watching briefly so statuses published right after the injection are seen.
  for (int i = 0; i < 20 && !g_stop; ++i) {
    poll_all();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  nlohmann::json rep;
  rep["seed"] = seed;
  rep["rate_hz"] = rate_hz;
  rep["duration_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  rep["write_failures"] = write_failures;
  nlohmann::json js = nlohmann::json::object();
  for (const auto& [topic, m] : sent) {
    std::uint64_t total = 0;
    for (const auto& [k, n] : m) {
      js[topic][k] = n;
      total += n;
    }
    js[topic]["total"] = total;
  }
  rep["sent"] = js;
  rep["topic_names"] = {{"state", "uuv/vehicle_state"},
                        {"command", "uuv/thrust_command"},
                        {"setpoint", "uuv/depth_setpoint"},
                        {"plan", "uuv/depth_plan"}};
  rep["observed"]["vehicle_state"] = w_state.count;
  rep["observed"]["depth_setpoint"] = w_sp.count;
  rep["observed"]["depth_plan"] = w_plan.count;
  rep["observed"]["thrust_command"] = {
      {"count", cs.count},
      {"non_finite", cs.non_finite},
      {"out_of_limits", cs.out_of_limits},
      {"min_n", cs.count > cs.non_finite ? nlohmann::json(cs.min) : nlohmann::json()},
      {"max_n", cs.count > cs.non_finite ? nlohmann::json(cs.max) : nlohmann::json()},
      {"limit_low_n", v.limits.low_n},
      {"limit_high_n", v.limits.high_n}};
  rep["observed"]["thrust_command"]["modes"] = command_modes;
  nlohmann::json gs = nlohmann::json::object();
  for (const auto& [id, states] : goal_states) gs[std::to_string(id)] = states;
  rep["observed"]["goal_status"] = gs;
  rep["observed"]["reached"] = reached;
  const std::string text = rep.dump(2);
  std::printf("%s\n", text.c_str());
  if (!report_path.empty()) {
    std::ofstream f(report_path);
    f << text << "\n";
    if (!f) {
      std::cerr << "uuv_inject: cannot write " << report_path << "\n";
      return 1;
    }
  }
  return 0;
}
