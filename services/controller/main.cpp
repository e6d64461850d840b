// uuv_controller — the depth controller: VehicleState + DepthPlan -> ThrustCommand.
//
//   uuv_controller [common options] [--dispatch listener|loop] [--on-generator-loss hold|surface]
//                  [--stall-warn S] [--stall-timeout S] [--report FILE]
//
// A thin shell over uuv::stack::ControllerCore (protocol: docs/services.md):
//  - every state passes its uuv::guard first (on the stack clock) and every plan its layout
//    check (dds::plan_from_msg: "malformed"), the vehicle's envelope (guard::check_plan) and
//    a decision time no later than the stack clock's future bound ("future");
//    a rejected one is dropped (rejected_inputs, logged rate limited) and refreshes no
//    watchdog;
//  - each answered state gets the plan evaluated at the state's own stamp; with the command
//    goes the reference it tracked (uuv/depth_setpoint, an observation: stamp = the state's);
//  - realtime: answers only the NEWEST state, and only one newer than the state answered last,
//    never waits; --dispatch listener (default) in the state reader's DDS listener, loop: in
//    the main thread;
//  - lockstep: answers EVERY state in order, each once the generator's watermark
//    (DepthPlan.final_through_ns) has reached its stamp, so the answer never depends on when
//    a plan arrived. Nothing decides on the wall clock: the stall detector only warns every
//    --stall-warn and exits 1 after --stall-timeout;
//  - the generator lost (its plan writer unmatched or not alive: DDS liveliness): HOLD, the
//    active plan flown to its end and its end depth held (or neutral with surface);
//  - FAILSAFE_NO_STATE (0 N) when no state came for one deadline, once per deadline
//    (stack::StateTimeout; realtime: monotonic clock, lockstep: a gap in the state stamps),
//    for at most the guard's stale bound: a controller whose last state is older than that
//    (e.g. it was stopped) publishes nothing until it answers a fresh state.
// Each listener takes only from its own reader (Fast DDS 2.9 holds that reader's lock); one
// mutex serialises the core; the per-state path allocates nothing.
#include "uuv/service/main.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/runtime.hpp"

namespace uuv {
namespace {
using service::mono_ns;
using stack::Nanos;

struct Args {
  std::string on_generator_loss = "hold";
  double stall_warn_s = 1.0;
  double stall_timeout_s = 120.0;
};

constexpr stack::ControlMode kModes[] = {
    stack::ControlMode::Idle, stack::ControlMode::Tracking, stack::ControlMode::Hold,
    stack::ControlMode::FailsafeNoState, stack::ControlMode::FailsafeNoSetpoint};

stack::ControllerCore::GeneratorLoss generator_loss(const Args& a) {
  if (a.on_generator_loss == "surface") return stack::ControllerCore::GeneratorLoss::Surface;
  return stack::ControllerCore::GeneratorLoss::Hold;
}

class Controller : service::ServiceBase {
 public:
  Controller(service::Context& ctx, const Args& a)
      : ServiceBase(ctx),
        commands_(part_, service::periodic_endpoint(ctx, dds::Role::kWriter, true)),
        observations_(part_, service::periodic_endpoint(ctx, dds::Role::kWriter, true)),
        ctl_(ctx.vehicle, generator_loss(a)),
        no_state_(ctx.deadline_ns()),
        stale_after_ns_(service::time_rules(ctx).max_age_ns),
        max_future_ns_(service::time_rules(ctx).max_future_ns),
        stall_(stack::from_s(a.stall_warn_s), stack::from_s(a.stall_timeout_s)),
        state_in_(service::state_input(ctx)),
        envelope_(guard::Envelope::from_vehicle(ctx.vehicle)) {
    meta_.reserve(512);  // > the readers' max_samples: no reallocation
    state_buf_.reserve(512);
    plan_buf_.reserve(8);
    cmd_msg_ = dds::to_msg(stack::ThrustSample{}, me_);  // the key (vehicle id) is set once
    sp_msg_ = dds::to_msg(stack::SetpointSample{}, me_);
    report_.count_offered(commands_);
    report_.count_offered(observations_);
  }

  ~Controller() {
    // Detach the listeners before the members they use.
    states_.reset();
    plans_.reset();
  }

  int run() {
    ctx_.log->info("{} clock, {:g} Hz, deadline {:.1f} ms, states answered in the {}",
                   service::to_string(ctx_.clock), ctx_.rate_hz,
                   1e-6 * static_cast<double>(ctx_.deadline_ns()),
                   dispatch_ == service::Dispatch::Listener ? "DDS listener" : "main loop");
    dds::EndpointOptions plan_options = service::vehicle_reader(ctx_);
    plan_options.on_event = [this](const dds::QosEvent& e) { on_plan_event(e); };
    plans_.emplace(part_, plan_options, service::on_data(dispatch_, wake_, [this] { on_plans(); }));
    states_.emplace(part_, service::periodic_endpoint(ctx_, dds::Role::kReader),
                    service::on_data(dispatch_, wake_, [this] { on_states(); }));
    report_.count_requested(*states_);
    // The handlers use plans_ / states_: both are built.
    plans_->listen();
    states_->listen();
    int rc = 0;
    while (!service::stop_requested() && rc == 0) {
      const bool woken = wake_.wait(std::chrono::nanoseconds(sleep_ns()));
      if (service::stop_requested()) break;  // the peers stop too: not a lost state
      if (woken) {                           // loop dispatch (listener: never woken)
        on_plans();
        on_states();
      }
      std::lock_guard<std::mutex> lock(mu_);
      apply_generator_liveliness();
      drain();
      if (!clock_.lockstep() && no_state_.due(mono_ns())) on_no_state(mono_ns());
      rc = check_stall();
    }
    std::lock_guard<std::mutex> lock(mu_);
    ctx_.log->info("stopping: {} states, {} commands, {} plans, {} states waited for the generator",
                   states_n_, commands_n_, plans_n_, plan_waits_);
    write_report();
    return rc;
  }

 private:
  /// Main-thread sleep: until the realtime no-state check is due, at most 50 ms.
  Nanos sleep_ns() {
    std::lock_guard<std::mutex> lock(mu_);
    const Nanos cap = 50'000'000;
    if (clock_.lockstep()) return cap;
    const Nanos now = mono_ns();
    return std::clamp<Nanos>(no_state_.next_check(now) - now, 1'000'000, cap);
  }

  /// The plan writer's liveliness and matching (a Fast DDS thread): the generator is lost
  /// when none is alive or matched any more. Applied to the core under the mutex.
  void on_plan_event(const dds::QosEvent& e) {
    if (e.kind != dds::QosEventKind::kMatched && e.kind != dds::QosEventKind::kLivelinessChanged)
      return;
    if (e.kind == dds::QosEventKind::kMatched) plan_writers_matched_.store(e.current);
    if (e.kind == dds::QosEventKind::kLivelinessChanged) plan_writers_alive_.store(e.current);
    wake_.notify();
  }

  void apply_generator_liveliness() {
    const bool seen = plan_writers_seen_.load();
    // Alive -1: no liveliness change reported yet (a matched writer counts as alive).
    const bool gone = plan_writers_matched_.load() <= 0 || plan_writers_alive_.load() == 0;
    const bool lost = seen && gone;
    if (lost == ctl_.generator_lost()) return;
    ctl_.set_generator_lost(lost);
    if (lost) {
      ++generator_lost_n_;
      ctx_.log->warn("trajectory generator lost (its plan writer is not alive): {}",
                     ctl_.has_plan()
                         ? "flying the active plan to its end, then holding its end depth"
                         : "no plan: idle");
    } else {
      ctx_.log->info("trajectory generator alive again");
    }
  }

  void on_plans() {  // listener: the plan reader's lock held
    std::lock_guard<std::mutex> lock(mu_);
    plan_buf_.clear();
    plans_->take_all(plan_buf_);
    for (const auto& m : plan_buf_) {
      stack::PlanMessage p;
      std::string why = dds::plan_from_msg(m, p);
      guard::Reason reason =
          guard::Reason::kNonFinite;  // a layout the wire cannot carry: malformed
      if (why.empty()) {
        if (const char* outside = guard::check_plan(envelope_, p)) {
          why = outside;
          reason = guard::Reason::kEnvelope;
        } else if (p.decided_at_ns > clock_.now() + max_future_ns_) {
          // A decision "made" at a state still to come would pin the reference: every real
          // decision made before it would then count as older.
          why = "decided_at_ns is in the future of the stack clock";
          reason = guard::Reason::kFuture;
        }
      }
      if (!why.empty()) {
        ++plans_rejected_[static_cast<std::size_t>(reason)];
        if (plan_reject_log_.should_log(reason, mono_ns()))
          ctx_.log->warn("uuv/depth_plan: rejected plan {} (seq {}): {}", m.plan_id(), m.seq(),
                         why);
        continue;
      }
      plan_writers_seen_.store(true);
      ++plans_n_;
      if (ctl_.on_plan(p))
        ctx_.log->debug("plan {} for goal {} starts at t = {:.3f} s", p.plan_id, p.newest().goal_id,
                        stack::to_s(p.newest().start_ns));
    }
    apply_generator_liveliness();
    drain();
  }

  void on_states() {  // listener: the state reader's lock held
    std::lock_guard<std::mutex> lock(mu_);
    state_buf_.clear();
    meta_.clear();
    states_->take_all(state_buf_, meta_);
    std::optional<stack::StateSample> newest;  // realtime: only the newest accepted state
    for (std::size_t i = 0; i < state_buf_.size(); ++i) {
      ++states_n_;
      const stack::StateSample s = dds::from_msg(state_buf_[i]);
      // Rejected: dropped before the core, refreshes no watchdog. Repeat: the lockstep
      // simulator re-sends state 0 until its answer arrives: answered once, the answer
      // re-sent (its reader may have matched after the first, which is then lost).
      const service::Input in = state_in_.check(s, meta_[i], clock_.now(), *ctx_.log);
      if (in == service::Input::kRepeat && clock_.lockstep() && s.step_k == 0 && answered_ == 1) {
        if (!observations_.write(sp_msg_)) service::write_failed(ctx_, "uuv/depth_setpoint");
        if (!commands_.write(cmd_msg_)) service::write_failed(ctx_, "uuv/thrust_command");
        ++resent_;
      }
      if (in != service::Input::kAccepted) continue;
      clock_.on_state(s.stamp_ns);
      if (clock_.lockstep()) {
        pending_.push_back(s);
        continue;
      }
      // Realtime: a state no newer than the one answered last (a second, valid writer of the
      // same vehicle) is history: answering it would send the reference back in time.
      if (answered_ > 0 && s.stamp_ns <= last_state_stamp_ns_) {
        ++older_;
        continue;
      }
      if (newest && newest->stamp_ns >= s.stamp_ns) {
        ++older_;
        continue;
      }
      if (newest) ++skipped_;
      newest = s;
    }
    apply_generator_liveliness();
    if (newest) answer(*newest);
    drain();
  }

  /// Lockstep: answers the waiting states in order while the generator's decisions for
  /// their stamps are final.
  void drain() {
    while (!pending_.empty() && ctl_.decided_through(pending_.front().stamp_ns)) {
      if (waiting_since_ns_ != 0) {
        const double waited = stack::to_s(mono_ns() - waiting_since_ns_);
        plan_wait_max_s_ = std::max(plan_wait_max_s_, waited);
        plan_wait_total_s_ += waited;
        waiting_since_ns_ = 0;
      }
      const stack::StateSample s = pending_.front();
      pending_.pop_front();
      answer(s);
    }
    if (!pending_.empty() && waiting_since_ns_ == 0) {
      waiting_since_ns_ = mono_ns();
      ++plan_waits_;
    }
  }

  void answer(const stack::StateSample& s) {
    // Lockstep: "no state for one deadline" in stack time = a gap in the state stamps.
    if (clock_.lockstep() && no_state_.due(s.stamp_ns)) on_no_state(s.stamp_ns);
    const stack::ControllerCore::Command c = ctl_.on_state(s);
    std::uint64_t setpoint_seq = 0;
    if (c.has_reference) {
      setpoint_seq = ++sp_seq_;
      dds::fill(sp_msg_, stack::setpoint_observation(c, s, setpoint_seq));
      if (!observations_.write(sp_msg_)) service::write_failed(ctx_, "uuv/depth_setpoint");
    }
    publish(c, &s, setpoint_seq);
    ++answered_;
    last_state_mono_ns_ = mono_ns();
    last_state_stamp_ns_ = s.stamp_ns;
    no_state_.on_state(clock_.lockstep() ? s.stamp_ns : last_state_mono_ns_);
    stall_.progress(mono_ns());
    // Deadline misses as of the last state answered: the shutdown's misses do not count.
    report_.freeze_deadlines();
  }

  /// No state for one deadline: neutral, unless the last state is older than the stale
  /// bound — then this controller's view is too old to command anything (it was stopped, or
  /// the stream has long gone): it stays silent and the consumers' watchdog holds neutral.
  void on_no_state(Nanos now_ns) {
    const Nanos last = clock_.lockstep() ? last_state_stamp_ns_ : last_state_mono_ns_;
    if (answered_ > 0 && now_ns - last > stale_after_ns_) {
      ++silent_no_state_;
      return;
    }
    publish(ctl_.on_state_timeout(), nullptr, 0);
  }

  void publish(const stack::ControllerCore::Command& c, const stack::StateSample* s,
               std::uint64_t setpoint_seq) {
    const Nanos stamp = clock_.lockstep() && s != nullptr ? s->stamp_ns : clock_.now();
    dds::fill(cmd_msg_, stack::thrust_sample(c, s, stamp, ++seq_, setpoint_seq));
    if (!commands_.write(cmd_msg_)) service::write_failed(ctx_, "uuv/thrust_command");
    ++commands_n_;
    ++modes_[static_cast<std::size_t>(c.mode)];
    if (last_mode_ && *last_mode_ == c.mode) return;
    const char* from = last_mode_ ? stack::to_string(*last_mode_) : "none";
    if (s != nullptr)
      ctx_.log->info("mode {} -> {} at state k={} (t = {:.3f} s, z = {:.3f} m)", from,
                     stack::to_string(c.mode), s->step_k, stack::to_s(s->stamp_ns), s->depth_m);
    else
      ctx_.log->warn("mode {} -> {}: no vehicle state for {:.1f} ms", from,
                     stack::to_string(c.mode), 1e-6 * static_cast<double>(no_state_.deadline()));
    last_mode_ = c.mode;
  }

  /// Lockstep stall detector: only while a state waits for the generator. Returns the exit code.
  int check_stall() {
    if (pending_.empty()) {
      stall_.progress(mono_ns());
      return 0;
    }
    const auto what = fmt::format(
        "the state of t = {:.3f} s waits for the generator's plan decisions (is a trajectory "
        "generator "
        "running with --clock lockstep?)",
        stack::to_s(pending_.front().stamp_ns));
    return stall_.check_and_log(mono_ns(), *ctx_.log, what) ? 1 : 0;
  }

  void write_report() {
    service::Report& rep = report_;
    rep["states"] = states_n_;
    rep["answered"] = answered_;
    rep["skipped"] = skipped_;
    rep["older_than_answered"] = older_;
    rep["state0_resent"] = resent_;  // lockstep: the answer to state 0 sent again
    rep["commands"] = commands_n_;
    rep["setpoints"] = sp_seq_;
    rep["plans"] = plans_n_;
    rep["generator_lost"] = generator_lost_n_;
    rep["no_state_silent"] = silent_no_state_;
    auto& modes = rep["modes"] = nlohmann::json::object();
    for (const auto m : kModes) modes[stack::to_string(m)] = modes_[static_cast<std::size_t>(m)];
    rep["plan_waits"] = plan_waits_;
    rep["plan_wait_max_ms"] = 1e3 * plan_wait_max_s_;
    rep["plan_wait_total_ms"] = 1e3 * plan_wait_total_s_;
    rep["stall_warnings"] = stall_.warnings();
    state_in_.report(rep);
    rep.input("uuv/depth_plan");
    rep.rejected("uuv/depth_plan", "malformed",
                 plans_rejected_[static_cast<std::size_t>(guard::Reason::kNonFinite)]);
    for (const auto r : {guard::Reason::kEnvelope, guard::Reason::kFuture})
      rep.rejected("uuv/depth_plan", guard::to_string(r),
                   plans_rejected_[static_cast<std::size_t>(r)]);
    rep.write(ctx_.report_file, *ctx_.log);
  }

  dds::Publisher<msg::ThrustCommand> commands_;
  dds::Publisher<msg::DepthSetpoint> observations_;
  stack::ControllerCore ctl_;
  stack::StateTimeout no_state_;
  Nanos stale_after_ns_;
  Nanos max_future_ns_;
  service::StallDetector stall_;
  service::StateInput state_in_;
  guard::Envelope envelope_;
  guard::RejectLog plan_reject_log_{1'000'000'000};
  std::atomic<int> plan_writers_matched_{0};
  std::atomic<int> plan_writers_alive_{-1};
  std::atomic<bool> plan_writers_seen_{false};
  std::mutex mu_;  ///< the core and everything below
  std::vector<msg::VehicleState> state_buf_;
  std::vector<msg::DepthPlan> plan_buf_;
  std::vector<dds::SampleMeta> meta_;
  std::deque<stack::StateSample>
      pending_;  ///< lockstep: states waiting for the generator's watermark
  Nanos waiting_since_ns_ = 0;
  msg::ThrustCommand cmd_msg_;
  msg::DepthSetpoint sp_msg_;
  std::optional<stack::ControlMode> last_mode_;
  Nanos last_state_mono_ns_ = 0;
  Nanos last_state_stamp_ns_ = 0;
  std::uint64_t seq_ = 0;
  std::uint64_t sp_seq_ = 0;
  std::uint64_t states_n_ = 0;
  std::uint64_t answered_ = 0;
  std::uint64_t skipped_ = 0;
  std::uint64_t older_ = 0;
  std::uint64_t commands_n_ = 0;
  std::uint64_t plans_n_ = 0;
  std::array<std::uint64_t, guard::kReasonCount> plans_rejected_{};
  std::uint64_t generator_lost_n_ = 0;
  std::uint64_t silent_no_state_ = 0;
  std::uint64_t plan_waits_ = 0;
  double plan_wait_max_s_ = 0;
  double plan_wait_total_s_ = 0;
  std::uint64_t resent_ = 0;
  std::array<std::uint64_t, std::size(kModes)> modes_{};
  // Declared last: destroyed (listeners detached) before everything they use.
  std::optional<dds::Subscriber<msg::DepthPlan>> plans_;
  std::optional<dds::Subscriber<msg::VehicleState>> states_;
};

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) {
  uuv::Args a;
  return uuv::service::run_service<
      uuv::Controller>(argc, argv, "controller", a, [&](CLI::App& app) {
    app.add_option(
           "--on-generator-loss,--on-setpoint-loss", a.on_generator_loss,
           "when the trajectory generator is lost: hold = fly the active plan to its end and hold "
           "its end depth, surface = neutral thrust (--on-setpoint-loss: the same option)")
        ->check(CLI::IsMember({"hold", "surface"}));
    app.add_option("--stall-warn", a.stall_warn_s,
                   "lockstep: warn every S seconds while a state waits for the generator")
        ->check(CLI::Range(0.01, 3600.0));
    app.add_option(
           "--stall-timeout", a.stall_timeout_s,
           "lockstep: exit 1 when a state waited this long for the generator [s] (0 = never)")
        ->check(CLI::Range(0.0, 86400.0));
  });
}
