// uuv_controller — the depth controller: VehicleState + DepthSetpoint -> ThrustCommand.
//
//   uuv_controller [common options] [--dispatch listener|loop] [--on-setpoint-loss hold|surface]
//                  [--stall-warn S] [--stall-timeout S] [--report FILE]
//
// A thin shell over uuv::stack::ControllerCore (protocol: services/README.md, step 3):
//  - every state and setpoint passes its uuv::guard first (on the stack clock); a rejected
//    one is dropped (rejected_inputs, logged rate limited) and refreshes no watchdog;
//  - realtime: answers only the NEWEST state, never waits (an older valid setpoint, else
//    FAILSAFE_NO_SETPOINT), and again when a plan's first setpoint comes for it (reanswers);
//    --dispatch listener (default) in the state reader's DDS listener, loop: main thread;
//  - lockstep: answers EVERY state in order with the setpoint for exactly its time
//    (stack::AnswerQueue: a state waits until the listener that delivers its setpoint
//    answers it); a republished state 0 is answered once. Nothing decides on the wall clock:
//    the stall detector only warns every --stall-warn and exits 1 after --stall-timeout;
//  - FAILSAFE_NO_STATE (0 N) when no state came for one deadline, once per deadline
//    (stack::StateTimeout; realtime: monotonic clock, lockstep: a gap in the state stamps).
// Each listener takes only from its own reader (Fast DDS 2.9 holds that reader's lock); one
// mutex serialises the core; the per-state path allocates nothing.
#include <algorithm>
#include <array>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/main.hpp"
#include "uuv/service/runtime.hpp"

namespace uuv {
namespace {
using service::mono_ns;
using stack::Nanos;

struct Args {
  std::string on_setpoint_loss = "hold";
  double stall_warn_s = 1.0, stall_timeout_s = 120.0;
};

constexpr stack::ControlMode kModes[] = {stack::ControlMode::Idle, stack::ControlMode::Tracking, stack::ControlMode::Hold,
                                         stack::ControlMode::FailsafeNoState, stack::ControlMode::FailsafeNoSetpoint};

class Controller : service::ServiceBase {
 public:
  Controller(service::Context& ctx, const Args& a)
      : ServiceBase(ctx),
        commands_(part_, service::periodic_endpoint(ctx, dds::Role::kWriter, true)),
        ctl_(ctx.vehicle, a.on_setpoint_loss == "surface" ? stack::ControllerCore::SetpointLoss::Surface
                                                          : stack::ControllerCore::SetpointLoss::Hold),
        no_state_(ctx.deadline_ns()),
        stall_(stack::from_s(a.stall_warn_s), stack::from_s(a.stall_timeout_s)),
        state_in_(service::state_input(ctx)),
        sp_in_(service::setpoint_input(ctx, false)) {
    for (auto* v : {&meta_, &sp_meta_}) v->reserve(512);  // > the readers' max_samples: no reallocation
    state_buf_.reserve(512);
    sp_buf_.reserve(512);
    cmd_msg_ = dds::to_msg(stack::ThrustSample{}, me_);  // the key (vehicle id) is set once
  }

  ~Controller() { states_.reset(), setpoints_.reset(); }  // detach the listeners before the members they use

  int run() {
    ctx_.log->info("{} clock, {:g} Hz, deadline {:.1f} ms, states answered in the {}",
                   service::to_string(ctx_.clock), ctx_.rate_hz, 1e-6 * static_cast<double>(ctx_.deadline_ns()),
                   dispatch_ == service::Dispatch::Listener ? "DDS listener" : "main loop");
    const auto ro = service::periodic_endpoint(ctx_, dds::Role::kReader);
    setpoints_.emplace(part_, ro, service::on_data(dispatch_, wake_, [this] { on_setpoints(); }));
    states_.emplace(part_, ro, service::on_data(dispatch_, wake_, [this] { on_states(); }));
    setpoints_->listen(), states_->listen();  // the handlers use setpoints_ / states_: both are built
    int rc = 0;
    while (!service::stop_requested() && rc == 0) {
      const bool woken = wake_.wait(std::chrono::nanoseconds(sleep_ns()));
      if (service::stop_requested()) break;  // the peers stop too: not a lost state
      if (woken) on_setpoints(), on_states();  // loop dispatch (listener: never woken)
      std::lock_guard<std::mutex> lock(mu_);
      if (no_state_.due(watch_now())) publish(ctl_.on_state_timeout(), nullptr);
      rc = check_stall();
    }
    std::lock_guard<std::mutex> lock(mu_);
    ctx_.log->info("stopping: {} states, {} commands, {} states waited for their setpoint", states_n_,
                   commands_n_, queue_.waits());
    write_report();
    return rc;
  }

 private:
  /// Main-thread sleep: until the realtime no-state check is due, at most 50 ms.
  Nanos sleep_ns() {
    std::lock_guard<std::mutex> lock(mu_);
    const Nanos cap = 50'000'000, now = watch_now();
    return clock_.lockstep() ? cap : std::clamp<Nanos>(no_state_.next_check(now) - now, 1'000'000, cap);
  }

  /// The watchdog's clock: realtime monotonic, lockstep the stack clock (state stamps).
  Nanos watch_now() const { return clock_.lockstep() ? clock_.now() : mono_ns(); }

  void on_setpoints() {  // listener: the setpoint reader's lock held
    std::lock_guard<std::mutex> lock(mu_);
    sp_buf_.clear();
    sp_meta_.clear();
    setpoints_->take_all(sp_buf_, sp_meta_);
    bool again = false;
    for (std::size_t i = 0; i < sp_buf_.size(); ++i) {
      if (sp_buf_[i].vehicle_id() != me_) continue;
      const stack::SetpointSample sp = dds::from_msg(sp_buf_[i]);
      if (sp_in_.check(sp, sp_meta_[i], clock_.now(), *ctx_.log) != service::Input::kAccepted) continue;
      again |= ctl_.on_setpoint(sp);  // the first setpoint of a plan starting at the state just answered
    }
    if (again && !clock_.lockstep()) publish(ctl_.reanswer(), &ctl_.last_state()), ++reanswers_;
    drain();
  }

  void on_states() {  // listener: the state reader's lock held
    std::lock_guard<std::mutex> lock(mu_);
    state_buf_.clear();
    meta_.clear();
    states_->take_all(state_buf_, meta_);
    std::optional<stack::StateSample> newest;  // realtime: only the newest accepted state
    for (std::size_t i = 0; i < state_buf_.size(); ++i) {
      if (state_buf_[i].vehicle_id() != me_) continue;
      ++states_n_;
      const stack::StateSample s = dds::from_msg(state_buf_[i]);
      // Rejected: dropped before the core, refreshes no watchdog. Repeat: the simulator re-sends
      // state 0 until its answer arrives: answered once, the answer re-sent (its reader may have
      // matched after the first, which is then lost: the loop would wait at state 0 forever).
      const service::Input in = state_in_.check(s, meta_[i], clock_.now(), *ctx_.log);
      if (in == service::Input::kRepeat && clock_.lockstep() && s.step_k == 0 && answered_ == 1) {
        if (!commands_.write(cmd_msg_)) service::write_failed(ctx_, "uuv/thrust_command");
        ++resent_;
      }
      if (in != service::Input::kAccepted) continue;
      clock_.on_state(s.stamp_ns);
      if (!clock_.lockstep()) {
        skipped_ += newest.has_value();
        newest = s;
      } else queue_.push(s);
    }
    if (newest) answer(*newest);
    drain();
  }

  /// Lockstep: answers the queued states in order while their setpoint is buffered.
  void drain() {
    queue_.drain([this](Nanos t) { return ctl_.has_setpoint_for(t); },
                 [this](const stack::StateSample& s) { answer(s); }, mono_ns());
  }

  void answer(const stack::StateSample& s) {
    // Lockstep: "no state for one deadline" in stack time = a gap in the state stamps.
    if (clock_.lockstep() && no_state_.due(s.stamp_ns)) publish(ctl_.on_state_timeout(), nullptr);
    publish(ctl_.on_state(s), &s);
    ++answered_;
    no_state_.on_state(watch_now());
    stall_.progress(mono_ns());
    // Deadline misses as of the last state answered: the shutdown's misses do not count.
    missed_offered_ = commands_.offered_deadline_missed();
    missed_requested_ = states_->requested_deadline_missed() + setpoints_->requested_deadline_missed();
  }

  void publish(const stack::ControllerCore::Command& c, const stack::StateSample* s) {
    const Nanos stamp = clock_.lockstep() && s != nullptr ? s->stamp_ns : clock_.now();
    dds::fill(cmd_msg_, stack::thrust_sample(c, s, stamp, ++seq_));
    if (!commands_.write(cmd_msg_)) service::write_failed(ctx_, "uuv/thrust_command");
    ++commands_n_;
    ++modes_[static_cast<std::size_t>(c.mode)];
    if (last_mode_ && *last_mode_ == c.mode) return;
    const char* from = last_mode_ ? stack::to_string(*last_mode_) : "none";
    if (s != nullptr)
      ctx_.log->info("mode {} -> {} at state k={} (t = {:.3f} s, z = {:.3f} m)", from, stack::to_string(c.mode),
                     s->step_k, stack::to_s(s->stamp_ns), s->depth_m);
    else
      ctx_.log->warn("mode {} -> {}: no vehicle state for {:.1f} ms", from, stack::to_string(c.mode),
                     1e-6 * static_cast<double>(no_state_.deadline()));
    last_mode_ = c.mode;
  }

  /// Lockstep stall detector: only while a state waits for its setpoint. Returns the exit code.
  int check_stall() {
    if (queue_.empty()) return stall_.progress(mono_ns()), 0;
    const auto what = fmt::format("the state of t = {:.3f} s waits for its setpoint (is a trajectory generator "
                                  "running with --clock lockstep?)", stack::to_s(queue_.front().stamp_ns));
    return stall_.check_and_log(mono_ns(), *ctx_.log, what) ? 1 : 0;
  }

  void write_report() {
    service::Report rep(ctx_);
    rep["states"] = states_n_;
    rep["answered"] = answered_;
    rep["skipped"] = skipped_;
    rep["reanswers"] = reanswers_;
    rep["state0_resent"] = resent_;  // lockstep: the answer to state 0 sent again
    rep["commands"] = commands_n_;
    auto& modes = rep["modes"] = nlohmann::json::object();
    for (const auto m : kModes) modes[stack::to_string(m)] = modes_[static_cast<std::size_t>(m)];
    rep["setpoint_waits"] = queue_.waits();
    rep["setpoint_wait_timeouts"] = 0;  // lockstep never gives up on a setpoint (stall detector)
    rep["setpoint_wait_max_ms"] = 1e3 * queue_.wait_max_s();
    rep["setpoint_wait_total_ms"] = 1e3 * queue_.wait_total_s();
    rep["stall_warnings"] = stall_.warnings();
    rep["deadline_missed_offered"] = missed_offered_;
    rep["deadline_missed_requested"] = missed_requested_;
    rep["deadline_missed_total_at_exit"] =
        commands_.offered_deadline_missed() + states_->requested_deadline_missed() + setpoints_->requested_deadline_missed();
    rep.deadline_misses(missed_offered_ + missed_requested_);
    state_in_.report(rep);
    sp_in_.report(rep);
    rep.write(ctx_.report_file, *ctx_.log);
  }

  dds::Publisher<msg::ThrustCommand> commands_;
  stack::ControllerCore ctl_;
  stack::StateTimeout no_state_;
  service::StallDetector stall_;
  service::StateInput state_in_;
  service::SetpointInput sp_in_;
  std::mutex mu_;  ///< the core and everything below
  std::vector<msg::VehicleState> state_buf_;
  std::vector<msg::DepthSetpoint> sp_buf_;
  std::vector<dds::SampleMeta> meta_, sp_meta_;
  stack::AnswerQueue queue_;  ///< lockstep: states waiting for their setpoint
  msg::ThrustCommand cmd_msg_;
  std::optional<stack::ControlMode> last_mode_;
  std::uint64_t seq_ = 0, states_n_ = 0, answered_ = 0, skipped_ = 0, commands_n_ = 0, reanswers_ = 0;
  std::uint64_t missed_offered_ = 0, missed_requested_ = 0, resent_ = 0;
  std::array<std::uint64_t, std::size(kModes)> modes_{};
  // Declared last: destroyed (listeners detached) before everything they use.
  std::optional<dds::Subscriber<msg::DepthSetpoint>> setpoints_;
  std::optional<dds::Subscriber<msg::VehicleState>> states_;
};

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) {
  uuv::Args a;
  return uuv::service::run_service<uuv::Controller>(argc, argv, "controller", a, [&](CLI::App& app) {
    app.add_option("--on-setpoint-loss", a.on_setpoint_loss,
                   "failsafe when the setpoints stop: hold = brake and hold depth, surface = neutral thrust")
        ->check(CLI::IsMember({"hold", "surface"}));
    app.add_option("--stall-warn", a.stall_warn_s,
                   "lockstep: warn every S seconds while a state waits for its setpoint")
        ->check(CLI::Range(0.01, 3600.0));
    app.add_option("--stall-timeout", a.stall_timeout_s,
                   "lockstep: exit 1 when a state waited this long for its setpoint [s] (0 = never)")
        ->check(CLI::Range(0.0, 86400.0));
  });
}
