// uuv_plant_simulator — the simulated vehicle: it presents exactly the hardware's interface
// and runs INSTEAD of the thruster driver and the depth sensor (docs/services.md).
//  - thrust: vehicle::SimVehicle = the driver's vehicle::ThrusterInterface (trust boundary,
//    contract: --arm / --arm-delay, lifecycle, watchdog, one clamp; uuv/thruster_status).
//  - sensor: uuv/vehicle_state k stamped on the nominal grid, step_k = k, seq = k + 1.
// Realtime: state k goes out once its stamp is past (SimVehicle::catch_up). Lockstep: waits for the
// ACCEPTED answer to state k, never substitutes a step (wall time: only the StallDetector), steps
// in the command reader's DDS listener, which has its own participant (sim_lockstep.hpp;
// docs/clocks-and-lockstep.md). Outputs: --trace (sim_trace.hpp), --report and the summary line
// (sim_report.hpp).
#include <algorithm>
#include <chrono>
#include <cstring>
#include <optional>
#include <thread>
#include <vector>

#include "latency.hpp"
#include "sim_lockstep.hpp"
#include "sim_options.hpp"
#include "sim_report.hpp"
#include "sim_trace.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/signals.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/runtime.hpp"
#include "uuv/service/thrust_input.hpp"
#include "uuv/vehicle/sim_vehicle.hpp"
#include "uuv/vehicle/stepping.hpp"

namespace uuv::sim {
namespace {

using namespace std::chrono_literals;
using service::mono_ns;
using stack::Nanos;
using SteadyClock = std::chrono::steady_clock;

class Simulator {
 public:
  Simulator(service::Context& ctx, const Options& o, std::unique_ptr<vehicle::SimPlant> plant)
      : ctx_(ctx),
        o_(o),
        lockstep_(ctx.lockstep()),
        veh_(std::move(plant), contract_params(ctx, o), ctx.vehicle, ctx.period_ns,
             1.0 / ctx.rate_hz),
        thrust_(veh_.thrust()),
        cmd_in_(ctx, thrust_),
        part_(service::participant_options(ctx)),
        state_pub_(part_, service::periodic_endpoint(ctx, dds::Role::kWriter)),
        cmd_part_(lockstep_ ? std::make_optional<dds::Participant>(command_participant(ctx))
                            : std::nullopt),
        cmd_sub_(
            cmd_part_ ? *cmd_part_ : part_, service::periodic_endpoint(ctx, dds::Role::kReader),
            lockstep_ ? std::function<void()>([this] { on_commands(); }) : std::function<void()>()),
        status_pub_(part_, service::status_endpoint(ctx)),  // lockstep: no deadline
        stall_(1'000'000'000, stack::from_s(o.step_timeout_s)),
        report_(ctx),
        limit_(vehicle::step_limit(o.duration_s, ctx.rate_hz)),
        wait_(mono_ns() + stack::from_s(o.startup_timeout_s), vehicle::LockstepWait::kRepublishNs,
              vehicle::LockstepWait::kFastRepublishNs, vehicle::LockstepWait::kFastRepublishes) {
    apply_sensor(ctx, o, veh_);
    report_.count_offered(state_pub_);
    report_.count_offered(status_pub_);
    report_.count_requested(cmd_sub_);
  }

  int run() {
    if (!o_.trace_file.empty() && !trace_.open(o_.trace_file)) {
      ctx_.log->error("--trace {}: {}", o_.trace_file, std::strerror(errno));
      return 2;
    }
    log_start(ctx_, o_, limit_);
    cmd_sub_.listen();  // on_commands (lockstep) uses members built after cmd_sub_
    while ((state_pub_.matched() < o_.min_state_readers || (lockstep_ && cmd_sub_.matched() < 1)) &&
           !dds::shutdown_requested() && mono_ns() < wait_.startup_end())
      std::this_thread::sleep_for(5ms);
    return lockstep_ ? run_lockstep() : run_realtime();
  }
  ~Simulator() { finish(); }  // report and trace on every exit path (also exceptions)

 private:
  void publish_state() {
    const stack::StateSample s = veh_.state();
    latency_.sent(s.seq);
    const auto t0 = SteadyClock::now();
    if (!state_pub_.write(dds::to_msg(s, ctx_.vehicle_id)))
      ctx_.log->warn("VehicleState {} was not written", s.step_k);
    if (lockstep_) steps_.wrote(t0, SteadyClock::now());
  }

  /// The trust boundary; accepted commands reach the contract at `contract_ns`.
  bool offer(const msg::ThrustCommand& m, const dds::SampleMeta& meta, Nanos guard_ns,
             Nanos contract_ns) {
    latency_.answered(m.state_seq());
    return cmd_in_.offer(m, meta, guard_ns, contract_ns, *ctx_.log).ok;
  }

  /// Thruster side of tick k, the trace row, the step to k + 1 and its state. False: done.
  bool step(std::uint64_t& k, Nanos contract_ns) {
    const auto& r = veh_.tick(contract_ns, lockstep_ ? veh_.stamp(k) : service::wall_ns());
    if (r.status_due) status_pub_.write(dds::to_msg(r.status, ctx_.vehicle_id));
    if (const char* text = vehicle::event_text(r.event))
      ctx_.log->log(vehicle::is_warning(r.event) ? spdlog::level::warn : spdlog::level::info,
                    "{} (step {})", text, k);
    trace_.row(k, r.t_s, r.depth_m, r.velocity_mps, r.accel_mps2, r.heave_force_n, r.neutral);
    if (limit_ && k == *limit_) return false;
    veh_.advance();
    k = veh_.k();
    publish_state();
    return true;
  }

  int run_realtime() {
    // The stamp grid is the schedule: state k + 1 goes out once the clock passed its stamp
    // (never stamped in the future), the clock being the wall clock at the start plus the
    // monotonic time since. A separate rate grid let catch_up coast a period the rate had not
    // skipped: stamps ran up to a period ahead of the wall clock (e2e_skew_ahead saw them).
    const Nanos wall0 = service::wall_ns(), mono0 = mono_ns();
    auto now = [&] { return wall0 + (mono_ns() - mono0); };
    veh_.set_stamp0(wall0);
    thrust_.start(mono_ns());
    publish_state();
    std::uint64_t k = 0;
    do {
      const Nanos due = veh_.stamp(veh_.k() + 1);
      for (Nanos t = now(); t < due && !dds::shutdown_requested(); t = now()) {
        if (cmd_sub_.wait(std::chrono::nanoseconds(std::min<Nanos>(due - t, 100'000'000))))
          drain(service::wall_ns());
      }
      if (dds::shutdown_requested()) break;
      if (const auto c = veh_.catch_up(now())) {  // the water moves on
        coasted_ += c;
        ++overruns_;
      }
      drain(service::wall_ns());
    } while (step(k, mono_ns()));
    return 0;
  }

  void take() {
    cmds_.clear();
    meta_.clear();
    cmd_sub_.take_all(cmds_, meta_);
  }

  void drain(Nanos guard_ns) {
    take();
    for (std::size_t i = 0; i < cmds_.size(); ++i) {
      offer(cmds_[i], meta_[i], guard_ns, mono_ns());
    }
  }

  /// Lockstep, the command reader's listener: the accepted answer to state k steps the plant
  /// and writes state k + 1 from here. A run that ends (or fails) wakes the main thread.
  void on_commands() {
    std::lock_guard<std::mutex> lock(run_.mu);
    if (!run_.stepping) return;  // before the start / after the end: the samples wait (or go)
    try {
      step_on_answer();
    } catch (const std::exception& e) {  // never out of a DDS listener
      ctx_.log->critical("{}", e.what());
      run_.stop(1);
    }
  }

  void step_on_answer() {  // run_.mu held
    take();
    for (std::size_t i = 0; i < cmds_.size() && !wait_.done(); ++i) {
      const auto& m = cmds_[i];
      if (wait_.wants(m.state_step_k()) && offer(m, meta_[i], veh_.stamp(k_), veh_.stamp(k_)))
        wait_.answered();
    }
    if (!wait_.done()) return;
    if (!step(k_, veh_.stamp(wait_.step()))) return run_.stop(0);
    wait_.begin(k_, mono_ns());
    run_.reached(k_, mono_ns());
  }

  /// Lockstep, main thread: starts the loop (state 0), then only watches it: state 0's
  /// republish and start-up bound, the stall detector, a stop request.
  int run_lockstep() {
    {
      std::lock_guard<std::mutex> lock(run_.mu);
      thrust_.start(0);  // simulated time
      publish_state();
      wait_.begin(0, mono_ns());
      run_.stepping = true;  // an answer to state 0 that comes meanwhile waits for mu, then steps
    }
    // No take from this thread: Fast DDS 2.9 runs the listener holding the reader's lock, which
    // then takes run_.mu; taking here under run_.mu would invert that order (a start-up deadlock).
    stall_.progress(mono_ns());
    for (std::uint64_t seen = 0;;) {
      run_.wait(std::chrono::nanoseconds(run_.step() == 0 ? 10'000'000 : 100'000'000));
      if (const int rc = run_.result(); rc >= 0) return rc;
      if (dds::shutdown_requested()) break;
      const Nanos now = mono_ns();
      const std::uint64_t k = run_.step();
      if (k != seen) {
        stall_.progress(run_.progress_ns());
        seen = k;
      }
      if (k == 0) {  // poll(): kWait once state 0 is answered
        std::lock_guard<std::mutex> lock(run_.mu);
        const auto a = wait_.poll(now);
        if (a == vehicle::LockstepWait::Action::kRepublish) publish_state();
        if (a != vehicle::LockstepWait::Action::kStartupTimeout) continue;
        log_startup_timeout(*ctx_.log, o_.startup_timeout_s, ctx_.vehicle_id, ctx_.domain_id);
        run_.stop(1);
        return 1;
      }
      if (stalled(*ctx_.log, stall_, now, k, o_.step_timeout_s)) {
        std::lock_guard<std::mutex> lock(run_.mu);
        run_.stop(1);
        return 1;
      }
    }
    std::lock_guard<std::mutex> lock(run_.mu);
    run_.stop(0);
    return 0;
  }

  void finish() {
    std::lock_guard<std::mutex> lock(run_.mu);  // the listener is out (and stays out)
    run_.stepping = false;
    trace_.close();
    cmd_in_.report(report_);
    report_["coasted_periods"] = coasted_;
    write_outputs(report_, *ctx_.log, ctx_.report_file, veh_, ctx_.rate_hz, latency_,
                  {cmd_in_.received(), stall_.warnings(), overruns_}, o_.plant.model,
                  lockstep_ ? &steps_ : nullptr);
  }

  service::Context& ctx_;
  Options o_;
  bool lockstep_;
  vehicle::SimVehicle veh_;
  vehicle::ThrusterInterface& thrust_;
  service::ThrustInput cmd_in_;  ///< the command input: trust boundary, commands_by_writer
  LockstepRun run_;              ///< declared before the command reader whose listener uses it
  dds::Participant part_;
  dds::Publisher<msg::VehicleState> state_pub_;
  std::optional<dds::Participant> cmd_part_;  ///< lockstep: the command reader's own participant
  dds::Subscriber<msg::ThrustCommand> cmd_sub_;
  dds::Publisher<msg::ThrusterStatus> status_pub_;  // QoS class status, as the driver's
  service::StallDetector stall_;
  service::Report report_;
  std::vector<msg::ThrustCommand> cmds_;
  std::vector<dds::SampleMeta> meta_;
  std::optional<std::uint64_t> limit_;
  vehicle::LockstepWait wait_;
  AnswerLatency latency_;
  StepTimes steps_;
  TraceFile trace_;
  std::uint64_t overruns_ = 0;
  std::uint64_t k_ = 0;  ///< lockstep: the step waited for
  std::uint64_t coasted_ = 0;
};

}  // namespace
}  // namespace uuv::sim

int main(int argc, char** argv) {
  using namespace uuv;
  sim::Options o;
  return service::run(
      argc, argv, "plant_simulator", [&](CLI::App& app) { sim::add_options(app, o); },
      [&](service::Context& ctx) -> int {
        std::unique_ptr<vehicle::SimPlant> plant = sim::load_plant(ctx, o);
        return plant ? sim::Simulator(ctx, o, std::move(plant)).run()
                     : 2;  // 2: load_plant said why
      },
      service::kReportOption);
}
