// uuv_bridge — the stack's topics to Foxglove WebSocket clients (Foxglove, Lichtblick, the
// browser console it serves), goals and aborts from control clients to the stack.
// docs/bridge.md: protocol, options, security, limits.
//
// DDS side (one thread): a reader per topic of topics.hpp, for every vehicle of the domain.
// The periodic topics are read BEST_EFFORT with no deadline in both clocks: the bridge is a
// viewer; in lockstep a reliable (KEEP_ALL) reader would back-pressure the loop whenever the
// bridge lags, a best-effort one never does. Each sample is serialized back to CDR with its
// generated PubSubType (encapsulation header included: byte-identical to what the writer
// sent for these @final XCDR1 types, what the recorder writes to MCAP too) and handed to the
// server, which never blocks this thread (per-client bounded queues, server.hpp).
// Periodic topics are decimated per vehicle to --max-rate; the others pass whole.
// Message timestamps are the samples' stamp_ns (the stack clock); the `time` capability
// broadcasts the stamp of the newest VehicleState, so lockstep and replays show stack time.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "goal_request.hpp"
#include "protocol.hpp"
#include "server.hpp"
#include "uuv/config/default_files.hpp"
#include "uuv/core/plant.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/participant.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/service_io.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/mcap/idl.hpp"
#include "uuv/service/runtime.hpp"
#include "uuv/stack/goal.hpp"

namespace uuv {
namespace {

using stack::Nanos;

struct Args {
  std::string address = "127.0.0.1";
  int port = 8765;
  std::string token_file;
  std::vector<std::string> allow_origins;
  std::size_t max_clients = 8;
  double max_rate_hz = 50;
  std::size_t queue = 256;
  double goals_per_s = 5;
  std::string www_dir;
};

constexpr const char* kFooter = R"(
Tokens: --token-file FILE with the lines "read: TOKEN" and/or "control: TOKEN" (or the
environment variables UUV_BRIDGE_READ_TOKEN / UUV_BRIDGE_CONTROL_TOKEN); clients give one as
ws://HOST:PORT/?token=TOKEN. Without a read token, reading needs none; without a control
token nobody may publish. Any address but a loopback one needs both tokens.
Publishing (control token): uuv/depth_goal and uuv/abort, encoding json. See docs/bridge.md.)";

bool loopback(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address == "localhost";
}

/// Reads "read: X" / "control: Y" lines ('#' comments); false with `error` naming file:line.
bool read_token_file(const std::string& path, std::string& read, std::string& control,
                     std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "--token-file " + path + ": cannot be read";
    return false;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto colon = line.find(':');
    const auto trim = [](std::string s) {
      const auto b = s.find_first_not_of(" \t");
      const auto e = s.find_last_not_of(" \t");
      return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
    };
    const std::string key = colon == std::string::npos ? trim(line) : trim(line.substr(0, colon));
    const std::string value =
        colon == std::string::npos ? std::string() : trim(line.substr(colon + 1));
    if ((key != "read" && key != "control") || value.empty()) {
      error = path + ":" + std::to_string(n) + ": expected 'read: TOKEN' or 'control: TOKEN'";
      return false;
    }
    if (value.size() < 16) {
      error = path + ":" + std::to_string(n) + ": " + key + " token shorter than 16 characters";
      return false;
    }
    (key == "read" ? read : control) = value;
  }
  return true;
}

bool valid_vehicle_id(const std::string& id) {
  if (id.empty() || id.size() > 31) return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
  });
}

/// The newest state of every vehicle seen, and the stack clock (any thread).
class StateBook {
 public:
  void on_state(const msg::VehicleState& m) {
    std::lock_guard<std::mutex> lock(mu_);
    stack::StateSample& s = states_[m.vehicle_id().to_string()];
    s.stamp_ns = m.stamp_ns();
    s.depth_m = m.depth_m();
    s.velocity_mps = m.velocity_mps();
  }
  bool latest(const std::string& vehicle, stack::StateSample& out) const {
    std::lock_guard<std::mutex> lock(mu_);
    const auto it = states_.find(vehicle);
    if (it == states_.end()) return false;
    out = it->second;
    return true;
  }

 private:
  mutable std::mutex mu_;
  std::map<std::string, stack::StateSample> states_;
};

/// The newest DepthPlan of every vehicle (any thread): the console's plan ahead.
class PlanBook {
 public:
  void on_plan(const msg::DepthPlan& m) {
    std::lock_guard<std::mutex> lock(mu_);
    plans_[m.vehicle_id().to_string()] = m;
  }
  bool latest(const std::string& vehicle, msg::DepthPlan& out) const {
    std::lock_guard<std::mutex> lock(mu_);
    const auto it = plans_.find(vehicle);
    if (it == plans_.end()) return false;
    out = it->second;
    return true;
  }

 private:
  mutable std::mutex mu_;
  std::map<std::string, msg::DepthPlan> plans_;
};

class TapBase {
 public:
  virtual ~TapBase() = default;
  /// Takes what the reader has and hands it to the server; returns the samples taken.
  virtual std::size_t drain() = 0;
  std::uint64_t serialize_failures = 0;
  std::uint64_t decimated = 0;
};

struct TapEnv {
  bridge::Server* server = nullptr;
  StateBook* states = nullptr;
  PlanBook* plans = nullptr;
  Nanos min_interval_ns = 0;  ///< periodic topics: per vehicle
  std::shared_ptr<spdlog::logger> log;
};

template <class T>
class Tap final : public TapBase {
 public:
  using Traits = dds::TopicTraits<T>;
  Tap(dds::Participant& part, std::uint32_t channel_id, const TapEnv& env, dds::DataWakeup& wake)
      : channel_id_(channel_id),
        env_(env),
        reader_(part, options(), [&wake] { wake.notify(); }),
        payload_(type_.m_typeSize) {
    reader_.listen();
  }

  std::size_t drain() override {
    buf_.clear();
    reader_.take_all(buf_);
    const Nanos now = service::mono_ns();
    for (const auto& m : buf_) {
      if constexpr (Traits::kQos == dds::QosClass::kPeriodic) {
        Nanos& last = last_sent_[m.vehicle_id().to_string()];
        if (last != 0 && now - last < env_.min_interval_ns) {
          ++decimated;
          continue;
        }
        last = now;
      }
      if constexpr (std::is_same_v<T, msg::VehicleState>) {
        env_.states->on_state(m);
        env_.server->publish_time(static_cast<std::uint64_t>(std::max<Nanos>(m.stamp_ns(), 0)));
      }
      if constexpr (std::is_same_v<T, msg::GoalStatus>) status(m);
      if constexpr (std::is_same_v<T, msg::DepthPlan>) env_.plans->on_plan(m);
      payload_.length = 0;
      payload_.pos = 0;
      if (!type_.serialize(const_cast<T*>(&m), &payload_)) {
        if (serialize_failures++ < 5)
          env_.log->warn("{}: cannot serialize a sample", Traits::kName);
        continue;
      }
      env_.server->publish(
          channel_id_, static_cast<std::uint64_t>(std::max<Nanos>(m.stamp_ns(), 0)),
          std::string(reinterpret_cast<const char*>(payload_.data), payload_.length));
    }
    return buf_.size();
  }

 private:
  static dds::EndpointOptions options() {
    dds::EndpointOptions o;
    // Periodic topics keep their class (periodic: best effort) in lockstep too: see the top.
    o.deadline = dds::kNoDeadline;
    return o;
  }

  void status(const msg::GoalStatus& m) {
    const stack::GoalStatusUpdate u = dds::from_msg(m);
    const bool bad = u.state == stack::GoalState::Rejected || u.state == stack::GoalState::Aborted;
    std::string text = "goal " + std::to_string(u.goal_id) + ": " + stack::to_string(u.state);
    if (!u.reason.empty()) text += ": " + u.reason;
    if (u.planned_arrival_ns > u.plan_start_ns && !bad)
      text += " (planned " + std::to_string(stack::to_s(u.planned_arrival_ns - u.plan_start_ns)) +
              " s)";
    env_.server->goal_status(m.vehicle_id().to_string(), u.goal_id,
                             bad ? bridge::StatusLevel::kError : bridge::StatusLevel::kInfo, text);
  }

  std::uint32_t channel_id_;
  TapEnv env_;
  dds::Subscriber<T> reader_;
  typename Traits::PubSubType type_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;
  std::vector<T> buf_;
  std::map<std::string, Nanos> last_sent_;
};

template <class T>
struct TypeTag {
  using type = T;
};

std::string schema_of(std::string_view scoped_type_name) {
  const auto p = scoped_type_name.rfind("::");
  const std::string file(scoped_type_name.substr(p + 2));
  return mcap::idl::self_contained_idl(config::data_dir() + "/idl", file + ".idl");
}

/// The console's goal preview: the plan the generator would compute from the vehicle's
/// newest state (uuv::stack::plan_goal, the generator's code), sampled for the plot.
std::string preview(const service::Context& ctx, const StateBook& states, const std::string& query,
                    int& http_status) {
  nlohmann::json r;
  http_status = 200;
  goal::Request req;
  req.depth = bridge::query_value(query, "depth_m");
  const std::string mode = bridge::query_value(query, "mode");
  if (!mode.empty()) req.mode = mode;
  const std::string arrival = bridge::query_value(query, "arrival_time_s");
  if (!arrival.empty() && !goal::parse_double(arrival, req.arrival_time_s)) {
    r["ok"] = false;
    r["reason"] = "arrival_time_s '" + arrival + "' is not a number";
    return r.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  std::string vehicle = bridge::query_value(query, "vehicle_id");
  if (vehicle.empty()) vehicle = ctx.vehicle_id;
  stack::Goal g;
  std::string why;
  if (!goal::make_goal(req, g, why)) {
    r["ok"] = false;
    r["reason"] = why;
    return r.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  why = stack::check_goal(ctx.vehicle, g);
  stack::StateSample from;
  const bool seen = states.latest(vehicle, from);
  core::DepthPlan plan;
  if (why.empty()) stack::plan_goal(ctx.vehicle, g, from, g.arrival_time_s, plan, why);
  r["vehicle_id"] = vehicle;
  r["from"] = {
      {"depth_m", from.depth_m}, {"velocity_mps", from.velocity_mps}, {"state_seen", seen}};
  if (!why.empty()) {
    r["ok"] = false;
    r["reason"] = why;
    return r.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  const double t0 = plan.start_time();
  const double te = plan.end_time();
  const int n = 200;
  nlohmann::json curve = nlohmann::json::array();
  double peak = 0;
  double energy = 0;
  const double dt = (te - t0) / n;
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + dt * i;
    const core::Setpoint sp = plan.evaluate(t);
    peak = std::max(peak, std::abs(sp.thrust_n));
    if (i < n) energy += core::thruster_power_w(ctx.vehicle.energy, sp.thrust_n) * dt;
    curve.push_back({t - t0, sp.depth_m, sp.velocity_mps, sp.thrust_n});
  }
  r["ok"] = true;
  r["arrival_s"] = te - t0;
  r["peak_thrust_n"] = peak;
  r["energy_j"] = energy;
  r["target_m"] = plan.target();
  r["curve"] = curve;  // [t from the plan start, depth, velocity, designed thrust]
  return r.dump();
}

/// The console's plan ahead: the newest DepthPlan of a vehicle evaluated by core::DepthPlan
/// (what the generator and the controller evaluate), in stack time [s].
std::string plan_curve(const service::Context& ctx, const PlanBook& plans, const std::string& query,
                       int& http_status) {
  nlohmann::json r;
  http_status = 200;
  std::string vehicle = bridge::query_value(query, "vehicle_id");
  if (vehicle.empty()) vehicle = ctx.vehicle_id;
  msg::DepthPlan m;
  stack::PlanMessage p;
  if (!plans.latest(vehicle, m)) {
    r["ok"] = false;
    r["reason"] = "no plan of vehicle '" + vehicle + "' seen yet";
    return r.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  const std::string why = dds::plan_from_msg(m, p);
  if (!why.empty() || p.plan_id == 0) {
    r["ok"] = false;
    r["reason"] = why.empty() ? std::string("no plan decided yet") : why;
    return r.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  nlohmann::json pieces = nlohmann::json::array();
  for (int i = 0; i < p.piece_count; ++i) {
    const stack::PlanPiece& piece = p.pieces[static_cast<std::size_t>(i)];
    const Nanos begin = piece.start_ns;
    // A piece is the reference until the next one starts; the newest one to its end.
    const Nanos end =
        i + 1 < p.piece_count ? p.pieces[static_cast<std::size_t>(i) + 1].start_ns : piece.end_ns();
    const int n = 200;
    nlohmann::json curve = nlohmann::json::array();
    for (int k = 0; k <= n; ++k) {
      const Nanos t = begin + (end - begin) * k / n;
      const core::Setpoint sp = piece.evaluate(t);
      curve.push_back({stack::to_s(t), sp.depth_m, sp.velocity_mps, sp.thrust_n});
    }
    pieces.push_back({{"goal_id", piece.goal_id},
                      {"start_s", stack::to_s(begin)},
                      {"end_s", stack::to_s(piece.end_ns())},
                      {"target_m", piece.plan.target()},
                      {"curve", curve}});
  }
  r["ok"] = true;
  r["vehicle_id"] = vehicle;
  r["plan_id"] = p.plan_id;
  r["pieces"] = pieces;  // curve: [stack time s, depth, velocity, designed thrust]
  return r.dump();
}

int run_bridge(service::Context& ctx, const Args& a) {
  bridge::ServerOptions so;
  so.address = a.address;
  so.port = static_cast<std::uint16_t>(a.port);
  so.max_clients = a.max_clients;
  so.data_queue = a.queue;
  so.goals_per_s = a.goals_per_s;
  so.log = ctx.log;
  if (const char* t = std::getenv("UUV_BRIDGE_READ_TOKEN")) so.read_token = t;
  if (const char* t = std::getenv("UUV_BRIDGE_CONTROL_TOKEN")) so.control_token = t;
  std::string error;
  if (!a.token_file.empty() &&
      !read_token_file(a.token_file, so.read_token, so.control_token, error)) {
    ctx.log->error("{}", error);
    return 2;
  }
  if (!loopback(a.address) && (so.read_token.empty() || so.control_token.empty())) {
    ctx.log->error(
        "--address {} is not a loopback address: both a read and a control token are required "
        "(--token-file)",
        a.address);
    return 2;
  }
  so.allowed_origins = a.allow_origins;
  so.allowed_origins.push_back("http://127.0.0.1:" + std::to_string(a.port));
  so.allowed_origins.push_back("http://localhost:" + std::to_string(a.port));
  so.www_dir = a.www_dir.empty() ? config::data_dir() + "/bridge/www" : a.www_dir;
  so.metadata = {{"domain_id", std::to_string(ctx.domain_id)},
                 {"vehicle_id", ctx.vehicle_id},
                 {"clock", ctx.lockstep() ? "lockstep" : "realtime"}};

  std::vector<bridge::ChannelInfo> channels;
  std::uint32_t next_id = 1;
  for (const auto& t : dds::kAllTopics) {
    bridge::ChannelInfo c;
    c.id = next_id++;
    c.topic = std::string(t.name);
    c.schema_name = std::string(t.type_name);
    try {
      c.schema = schema_of(t.type_name);
    } catch (const std::exception& e) {
      ctx.log->error("schema of {}: {}", t.type_name, e.what());
      return 1;
    }
    channels.push_back(std::move(c));
  }

  dds::Participant part(service::participant_options(ctx));
  dds::Publisher<msg::DepthGoal> goal_out(part);
  StateBook states;
  PlanBook plans;

  bridge::Callbacks cb;
  const auto send = [&](stack::Goal g, const std::string& vehicle) {
    g.stamp_ns = [&] {
      stack::StateSample s;
      const bool seen = states.latest(vehicle, s);
      return goal::goal_stamp_ns(ctx.lockstep(), seen ? s.stamp_ns : 0, service::wall_ns());
    }();
    goal_out.write(dds::to_msg(g, vehicle));
    ctx.log->info("goal {} sent: depth {} m, {} (vehicle {})", g.id, g.depth_m,
                  stack::to_string(g.kind), vehicle);
  };
  cb.goal = [&](const bridge::GoalJson& j, std::uint32_t& goal_id, std::string& vehicle) {
    vehicle = j.vehicle_id.empty() ? ctx.vehicle_id : j.vehicle_id;
    if (!valid_vehicle_id(vehicle))
      return std::string("goal: vehicle_id must be 1..31 of [A-Za-z0-9_-]");
    goal::Request r;
    r.depth = j.depth;
    r.mode = j.mode;
    r.arrival_time_s = j.arrival_time_s;
    r.goal_id = j.goal_id;
    stack::Goal g;
    std::string why;
    if (!goal::make_goal(r, g, why)) return "goal: " + why;
    // The generator's own static checks: a goal it would reject for them never reaches DDS.
    why = stack::check_goal(ctx.vehicle, g);
    if (!why.empty()) return "goal " + std::to_string(g.id) + " refused (not sent): " + why;
    send(g, vehicle);
    goal_id = g.id;
    return std::string();
  };
  cb.abort = [&](const std::string& requested, std::uint32_t& goal_id, std::string& vehicle) {
    vehicle = requested.empty() ? ctx.vehicle_id : requested;
    if (!valid_vehicle_id(vehicle))
      return std::string("abort: vehicle_id must be 1..31 of [A-Za-z0-9_-]");
    stack::StateSample s;
    if (!states.latest(vehicle, s))
      return "abort: no state of vehicle '" + vehicle + "' seen yet: nothing to hold";
    // Hold = a time-optimal goal to the depth the vehicle is at now (it preempts the active
    // goal, which the generator reports ABORTED).
    stack::Goal g;
    g.depth_m = std::clamp(s.depth_m, 0.0, ctx.vehicle.max_depth_m);
    g.kind = stack::GoalKind::TimeOptimal;
    g.id = goal::time_based_id();
    g.seq = 1;
    send(g, vehicle);
    goal_id = g.id;
    return std::string();
  };
  cb.api = [&](const std::string& name, const std::string& query, int& status) {
    if (name == "preview") return preview(ctx, states, query, status);
    if (name == "plan") return plan_curve(ctx, plans, query, status);
    status = 404;
    return std::string("{\"ok\":false,\"reason\":\"unknown api\"}");
  };

  bridge::Server server(so, channels, cb);
  try {
    server.start();
  } catch (const std::exception& e) {
    ctx.log->error("{}", e.what());
    return 1;
  }
  ctx.log->info("listening on ws://{}:{}/ (domain {}, {} clock, read token {}, control token {})",
                a.address, server.bound_port(), ctx.domain_id,
                ctx.lockstep() ? "lockstep" : "realtime", so.read_token.empty() ? "none" : "set",
                so.control_token.empty() ? "none" : "set");

  dds::DataWakeup wake;
  TapEnv env;
  env.server = &server;
  env.states = &states;
  env.plans = &plans;
  env.min_interval_ns = a.max_rate_hz > 0 ? static_cast<Nanos>(1e9 / a.max_rate_hz) : 0;
  env.log = ctx.log;
  std::vector<std::unique_ptr<TapBase>> taps;
  const auto add = [&](auto tag) {
    using T = typename decltype(tag)::type;
    const auto it = std::find_if(
        channels.begin(), channels.end(),
        [](const bridge::ChannelInfo& c) { return c.topic == dds::TopicTraits<T>::kName; });
    taps.push_back(std::make_unique<Tap<T>>(part, it->id, env, wake));
  };
  add(TypeTag<msg::DepthGoal>{});
  add(TypeTag<msg::GoalStatus>{});
  add(TypeTag<msg::DepthPlan>{});
  add(TypeTag<msg::DepthSetpoint>{});
  add(TypeTag<msg::VehicleState>{});
  add(TypeTag<msg::ThrustCommand>{});
  add(TypeTag<msg::ThrusterStatus>{});
  static_assert(dds::kAllTopics.size() == 7, "a topic of topics.hpp has no tap here");

  std::uint64_t samples = 0;
  while (!service::stop_requested()) {
    wake.wait(std::chrono::milliseconds(100));
    for (auto& t : taps) samples += t->drain();
  }
  const bridge::ServerCounters c = server.counters();
  server.stop();
  std::uint64_t decimated = 0;
  for (const auto& t : taps) decimated += t->decimated;
  service::Report rep(ctx);
  rep["samples"] = samples;
  rep["decimated"] = decimated;
  rep["clients_accepted"] = c.clients_accepted;
  rep["handshakes_rejected"] = c.handshakes_rejected;
  rep["messages_sent"] = c.messages_sent;
  rep["data_dropped"] = c.data_dropped;
  rep["clients_overflowed"] = c.clients_overflowed;
  rep["goals_sent"] = c.goals_sent;
  rep["goals_refused"] = c.goals_refused;
  rep["client_errors"] = c.client_errors;
  rep.write(ctx.report_file, *ctx.log);
  ctx.log->info(
      "stopping: {} samples, {} clients, {} messages sent, {} dropped, {} goals sent, {} refused",
      samples, c.clients_accepted, c.messages_sent, c.data_dropped, c.goals_sent, c.goals_refused);
  return 0;
}

int entry(int argc, char** argv) {
  Args a;
  return service::run(
      argc, argv, "bridge",
      [&](CLI::App& app) {
        app.description("uuv bridge: Foxglove WebSocket server and browser console of the stack");
        app.add_option("--address", a.address,
                       "listen address (default 127.0.0.1; others need both tokens)");
        app.add_option("--port", a.port, "TCP port (0: any free one, logged)")
            ->check(CLI::Range(0, 65535));
        app.add_option("--token-file", a.token_file, "file with 'read: TOKEN' / 'control: TOKEN'");
        app.add_option("--allow-origin", a.allow_origins,
                       "a browser Origin allowed besides http://127.0.0.1:PORT and "
                       "http://localhost:PORT (repeatable)");
        app.add_option("--max-clients", a.max_clients, "WebSocket clients at a time")
            ->check(CLI::Range(1, 64));
        app.add_option("--max-rate", a.max_rate_hz,
                       "periodic topics: at most this rate per vehicle to clients [Hz] (0: all)")
            ->check(CLI::NonNegativeNumber);
        app.add_option("--queue", a.queue, "per client: data messages queued (oldest dropped)")
            ->check(CLI::Range(1, 100000));
        app.add_option("--goals-per-s", a.goals_per_s,
                       "per client: goals per second (abort exempt)")
            ->check(CLI::PositiveNumber);
        app.add_option("--www", a.www_dir, "console files (default: <share>/bridge/www)");
        app.footer(kFooter);
      },
      [&](service::Context& ctx) { return run_bridge(ctx, a); }, service::kReportOption);
}

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) { return uuv::entry(argc, argv); }
