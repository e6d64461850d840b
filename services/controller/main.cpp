// uuv_controller — the depth controller: VehicleState + DepthSetpoint -> ThrustCommand.
//
//   uuv_controller [common options] [--startup-timeout S] [--step-timeout S]
//                  [--dispatch listener|loop] [--on-setpoint-loss hold|surface] [--report FILE]
//
// A thin shell over uuv::stack::ControllerCore (protocol: services/README.md, step 3):
//  - realtime: answers only the NEWEST state and never waits; the core takes the buffered
//    setpoint for the state's time (else the newest still-valid older one, else
//    FAILSAFE_NO_SETPOINT: brake and hold). By default (--dispatch listener) the state is
//    answered directly in the state reader's DDS listener, on the Fast DDS receive thread
//    that delivered it: one thread hand-off less on the state -> command path than waking
//    the main thread, which matters under CPU contention (the other services wake on the
//    same state). Each listener takes only from its own reader (Fast DDS 2.9 calls
//    on_data_available holding that reader's lock, so taking from the other reader there
//    could deadlock); one mutex serialises the core. --dispatch loop answers in the main
//    thread's wait loop instead (the lockstep structure);
//  - lockstep: answers every state in order and, when the setpoint for exactly that state's
//    time is not buffered yet, waits for it on the setpoint reader (bounded by
//    --startup-timeout until the first setpoint ever arrived, then --step-timeout; after
//    the bound the core decides: idle or hold);
//  - no state for one deadline (after states had flowed): FAILSAFE_NO_STATE with 0 N, one
//    command per deadline period while states are missing.
// The per-state path allocates nothing and logs nothing: buffers are reserved up front, no
// command message is reused (dds::fill), and a mode change is logged after the
// command has been written.
// The report (--report, JSON, written at exit): states, commands, modes histogram,
// setpoint waits, cpu_s, rss_bytes.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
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
using SteadyClock = std::chrono::steady_clock;

struct Args {
  double startup_timeout_s = 30.0;
  double step_timeout_s = 1.0;
  std::string dispatch = "listener";
  std::string on_setpoint_loss = "hold";
  std::string report;
};

constexpr std::size_t kModes = 5;  // stack::ControlMode enumerators
constexpr stack::ControlMode kAllModes[kModes] = {
    stack::ControlMode::Idle, stack::ControlMode::Tracking, stack::ControlMode::Hold,
    stack::ControlMode::FailsafeNoState, stack::ControlMode::FailsafeNoSetpoint};

struct Stats {
  std::uint64_t states = 0;    ///< states of this vehicle received
  std::uint64_t answered = 0;  ///< states answered with a command
  std::uint64_t skipped = 0;   ///< realtime: older states superseded by a newer one
  std::uint64_t commands = 0;  ///< commands written (answers + failsafe no-state)
  std::array<std::uint64_t, kModes> modes{};
  std::uint64_t missed_offered = 0, missed_requested = 0;  ///< deadline misses while states flowed
  std::uint64_t setpoint_waits = 0;     ///< lockstep: states that had to wait for their setpoint
  std::uint64_t setpoint_timeouts = 0;  ///< ... of which the bound expired
  double setpoint_wait_max_s = 0, setpoint_wait_total_s = 0;
};

/// Periodic-class endpoint options. Lockstep uses the periodic_lockstep class on every
/// state/setpoint/command endpoint. Deadlines: realtime = ctx.deadline_ns() on both sides
/// (README). In lockstep the deadline is only a wall-clock stall detector (profiles.xml:
/// 1 s): readers request max(ctx deadline, 1 s) and writers offer min(ctx deadline, 1 s),
/// so a pair matches (offered <= requested) whether the peer overrides the deadline or
/// keeps the profile's.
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

std::size_t mode_index(stack::ControlMode m) { return static_cast<std::size_t>(m); }

void write_report(const std::string& path, const Stats& s, const service::Context& ctx,
                  double duration_s, std::uint64_t missed_at_exit) {
  if (path.empty()) return;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    ctx.log->error("cannot write the report {}", path);
    return;
  }
  std::fprintf(f,
               "{\n  \"service\": \"controller\",\n  \"clock\": \"%s\",\n  \"rate_hz\": %.17g,\n",
               ctx.clock == service::Clock::Lockstep ? "lockstep" : "realtime", ctx.rate_hz);
  std::fprintf(
      f,
      "  \"states\": %llu,\n  \"answered\": %llu,\n  \"skipped\": %llu,\n  \"commands\": %llu,\n",
      static_cast<unsigned long long>(s.states), static_cast<unsigned long long>(s.answered),
      static_cast<unsigned long long>(s.skipped), static_cast<unsigned long long>(s.commands));
  std::fprintf(f, "  \"modes\": {");
  for (std::size_t i = 0; i < kModes; ++i)
    std::fprintf(f, "%s\"%s\": %llu", i ? ", " : "", stack::to_string(kAllModes[i]),
                 static_cast<unsigned long long>(s.modes[i]));
  std::fprintf(f, "},\n");
  std::fprintf(f,
               "  \"setpoint_waits\": %llu,\n  \"setpoint_wait_timeouts\": %llu,\n"
               "  \"setpoint_wait_max_ms\": %.6f,\n  \"setpoint_wait_total_ms\": %.6f,\n",
               static_cast<unsigned long long>(s.setpoint_waits),
               static_cast<unsigned long long>(s.setpoint_timeouts), 1e3 * s.setpoint_wait_max_s,
               1e3 * s.setpoint_wait_total_s);
  std::fprintf(f,
               "  \"deadline_missed_offered\": %llu,\n  \"deadline_missed_requested\": %llu,\n"
               "  \"deadline_missed_total_at_exit\": %llu,\n",
               static_cast<unsigned long long>(s.missed_offered),
               static_cast<unsigned long long>(s.missed_requested),
               static_cast<unsigned long long>(missed_at_exit));
  std::fprintf(f, "  \"duration_s\": %.6f,\n  \"cpu_s\": %.6f,\n  \"rss_bytes\": %ld\n}\n",
               duration_s, service::cpu_seconds(), service::resident_bytes());
  std::fclose(f);
}

using dds::DataWakeup;

class ControllerService {
 public:
  ControllerService(service::Context& ctx, const Args& a)
      : ctx_(ctx),
        a_(a),
        lockstep_(ctx.clock == service::Clock::Lockstep),
        listener_(!lockstep_ && a.dispatch == "listener"),
        me_(ctx.vehicle_id),
        deadline_(ctx.deadline_ns()),
        part_(dds::ParticipantOptions{ctx.domain_id, ctx.profiles_file,
                                      std::string(dds::kParticipantProfile), ctx.name}),
        commands_(part_, periodic(ctx, dds::Role::kWriter)),
        ctl_(ctx.vehicle, a.on_setpoint_loss == "surface" ? stack::ControllerCore::SetpointLoss::Surface
                                                          : stack::ControllerCore::SetpointLoss::Hold) {
    state_buf_.reserve(512);  // > the readers' max_samples: take_all never reallocates
    sp_buf_.reserve(512);
    cmd_msg_ = dds::to_msg(stack::ThrustSample{}, me_);  // the key (vehicle id) is set once
  }

  int run() {
    const auto started = SteadyClock::now();
    ctx_.log->info("{} clock, {:g} Hz, deadline {:.1f} ms, {}", lockstep_ ? "lockstep" : "realtime",
                   ctx_.rate_hz, 1e-6 * static_cast<double>(deadline_.count()),
                   lockstep_ ? "waiting for the setpoint of every state"
                             : (listener_ ? "states answered in the DDS listener"
                                          : "states answered in the wait loop"));
    // The readers last: their listeners use everything above.
    const dds::EndpointOptions ro = periodic(ctx_, dds::Role::kReader);
    if (listener_) {
      setpoints_.emplace(part_, ro, [this] { on_setpoint_data(); });
      states_.emplace(part_, ro, [this] { on_state_data(); });
      // Samples that arrived before this stay in the readers: the next arrival takes them.
      // (Never take from the main thread while holding mu_: the listeners lock in the
      // order reader -> mu_.)
      accepting_.store(true, std::memory_order_release);
      run_listener_watchdog();
      accepting_.store(false, std::memory_order_release);
    } else {
      setpoints_.emplace(part_, ro, [this] { sp_wake_.notify(); });
      states_.emplace(part_, ro, [this] { state_wake_.notify(); });
      run_loop();
    }
    std::lock_guard<std::mutex> lock(mu_);
    const std::uint64_t missed_at_exit = commands_.offered_deadline_missed() +
                                         states_->requested_deadline_missed() +
                                         setpoints_->requested_deadline_missed();
    ctx_.log->info("stopping: {} states, {} commands, {} lockstep setpoint waits ({} timed out)",
                   st_.states, st_.commands, st_.setpoint_waits, st_.setpoint_timeouts);
    write_report(a_.report, st_, ctx_,
                 std::chrono::duration<double>(SteadyClock::now() - started).count(),
                 missed_at_exit);
    return 0;
  }

  ~ControllerService() {
    accepting_.store(false, std::memory_order_release);
    states_.reset();  // detach the listeners before the members they use go
    setpoints_.reset();
  }

 private:
  // ---- shared by both dispatch modes (callers hold mu_ in listener mode) -----------------

  /// Takes every buffered setpoint of this vehicle into the core.
  void take_setpoints() {
    sp_buf_.clear();
    setpoints_->take_all(sp_buf_);
    for (const auto& m : sp_buf_) {
      if (m.vehicle_id() != me_) continue;
      ctl_.on_setpoint(dds::from_msg(m));
      setpoint_ever_ = true;
    }
  }

  /// Answers one state: core, command, bookkeeping. The per-state path: no allocation, no
  /// logging (except a mode change, after the write).
  void answer(const stack::StateSample& s) {
    latest_stamp_ = s.stamp_ns;
    publish(ctl_.on_state(s), &s);
    ++st_.answered;
    have_state_ = true;
    last_state_rx_ = SteadyClock::now();
    // Deadline misses as of the last state answered (atomics): the misses of the shutdown,
    // when the peers stop one after the other, do not count.
    st_.missed_offered = commands_.offered_deadline_missed();
    st_.missed_requested =
        states_->requested_deadline_missed() + setpoints_->requested_deadline_missed();
  }

  void publish(const stack::ControllerCore::Command& c, const stack::StateSample* s) {
    stack::ThrustSample t;
    t.stamp_ns = lockstep_ ? latest_stamp_ : service::wall_ns();
    t.seq = ++seq_;
    t.heave_force_n = c.thrust_n;
    t.mode = c.mode;
    t.s_mps = c.s_mps;
    t.setpoint_seq = c.setpoint_seq;
    if (s != nullptr) {
      t.state_seq = s->seq;
      t.state_step_k = s->step_k;
      t.state_stamp_ns = s->stamp_ns;
    }
    dds::fill(cmd_msg_, t);
    commands_.write(cmd_msg_);
    ++st_.commands;
    ++st_.modes[mode_index(c.mode)];
    if (!last_mode_ || *last_mode_ != c.mode) log_mode(c.mode, s);
  }

  void log_mode(stack::ControlMode m, const stack::StateSample* s) {
    const char* from = last_mode_ ? stack::to_string(*last_mode_) : "none";
    if (s != nullptr)
      ctx_.log->info("mode {} -> {} at state k={} (t = {:.3f} s, z = {:.3f} m)", from,
                     stack::to_string(m), s->step_k, stack::to_s(s->stamp_ns), s->depth_m);
    else
      ctx_.log->warn("mode {} -> {}: no vehicle state for {:.1f} ms", from, stack::to_string(m),
                     1e-6 * static_cast<double>(deadline_.count()));
    last_mode_ = m;
  }

  /// No state for one deadline (after states had flowed): FAILSAFE_NO_STATE, once per
  /// deadline period. Returns the next time it has to look again.
  SteadyClock::time_point check_no_state(SteadyClock::time_point now) {
    if (!have_state_) return now + deadline_;
    if (now - last_state_rx_ >= deadline_ && now - last_failsafe_ >= deadline_) {
      publish(ctl_.on_state_timeout(), nullptr);
      last_failsafe_ = now;
    }
    return std::max(last_state_rx_, last_failsafe_) + deadline_;
  }

  // ---- realtime, listener dispatch --------------------------------------------------------

  void on_setpoint_data() {  // Fast DDS thread, the setpoint reader's lock held
    if (!accepting_.load(std::memory_order_acquire)) return;
    std::lock_guard<std::mutex> lock(mu_);
    take_setpoints();
  }

  void on_state_data() {  // Fast DDS thread, the state reader's lock held
    if (!accepting_.load(std::memory_order_acquire)) return;
    std::lock_guard<std::mutex> lock(mu_);
    state_buf_.clear();
    states_->take_all(state_buf_);
    const msg::VehicleState* newest = nullptr;
    for (const auto& m : state_buf_) {
      if (m.vehicle_id() != me_) continue;
      ++st_.states;
      if (newest != nullptr) ++st_.skipped;
      newest = &m;
    }
    if (newest != nullptr) answer(dds::from_msg(*newest));
  }

  /// The main thread only runs the no-state watchdog while the listeners do the work.
  void run_listener_watchdog() {
    auto next = SteadyClock::now() + deadline_;
    while (!dds::shutdown_requested()) {
      std::this_thread::sleep_until(
          std::min(next, SteadyClock::now() + std::chrono::milliseconds(50)));
      if (dds::shutdown_requested()) break;  // the peers stop too: not a lost state
      std::lock_guard<std::mutex> lock(mu_);
      next = check_no_state(SteadyClock::now());
    }
  }

  // ---- lockstep (and realtime with --dispatch loop): the main thread's wait loop ----------

  /// Lockstep: waits (bounded) until the setpoint for exactly `stamp` is buffered.
  void wait_setpoint_for(stack::Nanos stamp) {
    const auto t0 = SteadyClock::now();
    const double bound_s = setpoint_ever_ ? a_.step_timeout_s : a_.startup_timeout_s;
    const auto end = t0 + std::chrono::duration_cast<SteadyClock::duration>(
                              std::chrono::duration<double>(bound_s));
    ++st_.setpoint_waits;
    while (!ctl_.has_setpoint_for(stamp) && !dds::shutdown_requested()) {
      const auto now = SteadyClock::now();
      if (now >= end) {
        ++st_.setpoint_timeouts;
        ctx_.log->warn(
            "no setpoint for t = {:.3f} s within {:g} s: the controller decides without it",
            stack::to_s(stamp), bound_s);
        break;
      }
      if (sp_wake_.wait(std::min<SteadyClock::duration>(end - now, std::chrono::milliseconds(100))))
        take_setpoints();
    }
    const double waited = std::chrono::duration<double>(SteadyClock::now() - t0).count();
    st_.setpoint_wait_max_s = std::max(st_.setpoint_wait_max_s, waited);
    st_.setpoint_wait_total_s += waited;
  }

  void run_loop() {
    while (!dds::shutdown_requested()) {
      state_wake_.wait(deadline_);
      take_setpoints();
      state_buf_.clear();
      states_->take_all(state_buf_);
      const msg::VehicleState* newest = nullptr;
      for (const auto& m : state_buf_) {
        if (m.vehicle_id() != me_) continue;
        ++st_.states;
        if (!lockstep_) {  // realtime: only the newest, never wait
          if (newest != nullptr) ++st_.skipped;
          newest = &m;
          continue;
        }
        const stack::StateSample s = dds::from_msg(m);
        if (!ctl_.has_setpoint_for(s.stamp_ns)) wait_setpoint_for(s.stamp_ns);
        if (dds::shutdown_requested()) break;
        answer(s);
      }
      if (newest != nullptr) answer(dds::from_msg(*newest));
      check_no_state(SteadyClock::now());
    }
  }

  service::Context& ctx_;
  const Args& a_;
  const bool lockstep_, listener_;
  const std::string& me_;
  const std::chrono::nanoseconds deadline_;
  dds::Participant part_;
  dds::Publisher<msg::ThrustCommand> commands_;
  stack::ControllerCore ctl_;
  std::mutex mu_;  ///< listener mode: the core and everything below
  Stats st_;
  std::vector<msg::VehicleState> state_buf_;
  std::vector<msg::DepthSetpoint> sp_buf_;
  msg::ThrustCommand cmd_msg_;
  std::uint64_t seq_ = 0;
  bool setpoint_ever_ = false, have_state_ = false;
  stack::Nanos latest_stamp_ = 0;
  std::optional<stack::ControlMode> last_mode_;
  SteadyClock::time_point last_state_rx_{}, last_failsafe_{};
  std::atomic<bool> accepting_{false};
  DataWakeup state_wake_, sp_wake_;  ///< loop dispatch: set by the readers' data callbacks
  // Declared last: destroyed (listeners detached) before everything they use.
  std::optional<dds::Subscriber<msg::DepthSetpoint>> setpoints_;
  std::optional<dds::Subscriber<msg::VehicleState>> states_;
};

int run_controller(service::Context& ctx, const Args& a) {
  ControllerService svc(ctx, a);
  return svc.run();
}

int entry(int argc, char** argv) {
  Args a;
  return service::run(
      argc, argv, "controller",
      [&](CLI::App& app) {
        app.add_option("--startup-timeout", a.startup_timeout_s,
                       "lockstep: wait for the first setpoint ever at most this long [s]")
            ->check(CLI::Range(0.0, 3600.0));
        app.add_option("--step-timeout", a.step_timeout_s,
                       "lockstep: wait for the setpoint of each state at most this long [s]")
            ->check(CLI::Range(0.0, 3600.0));
        app.add_option("--dispatch", a.dispatch,
                       "realtime: answer each state in the state reader's DDS listener (default) "
                       "or in the main thread's wait loop")
            ->check(CLI::IsMember({"listener", "loop"}));
        app.add_option("--on-setpoint-loss", a.on_setpoint_loss,
                       "failsafe when the setpoints stop (e.g. topside link lost): hold = brake "
                       "and hold depth, surface = neutral thrust (floats up)")
            ->check(CLI::IsMember({"hold", "surface"}));
        app.add_option("--report", a.report, "JSON report written at exit");
      },
      [&](service::Context& ctx) { return run_controller(ctx, a); });
}

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) { return uuv::entry(argc, argv); }
