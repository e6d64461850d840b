// The runtime's thrust-command input, shared by the two services that sit behind the
// thruster contract (thruster driver, plant simulator): one received uuv/thrust_command
// sample -> who wrote it (dds::WriterStats, report "commands_by_writer") -> the trust
// boundary and the contract (vehicle::ThrusterInterface::offer) -> a rate-limited log line
// for a rejection -> the report (rejected_inputs."uuv/thrust_command" by reason and
// commands_by_writer). The service only says at which guard time and contract time a sample
// is judged (realtime: the DDS reception time, see realtime_guard_now(); lockstep: its
// stack clock).
//
//   service::ThrustInput in(ctx, thrust);                 // ctx: realtime or lockstep
//   for (i ...) in.offer(msgs[i], meta[i], now, contract_now, *ctx.log);  // the reader
//   in.report(rep);                                      // takes this vehicle's samples only
#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <string>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/dds/writer_stats.hpp"
#include "uuv/guard/input_guard.hpp"
#include "uuv/service/clock.hpp"
#include "uuv/service/guarded.hpp"
#include "uuv/service/report.hpp"
#include "uuv/service/service.hpp"
#include "uuv/vehicle/command_intake.hpp"

namespace uuv::service {

class ThrustInput {
 public:
  static constexpr const char* kTopic = "uuv/thrust_command";

  /// `realtime`: samples are judged at their DDS reception time (realtime_guard_now); the
  /// interface must outlive this input.
  ThrustInput(vehicle::ThrusterInterface& thrust, bool realtime)
      : thrust_(thrust), realtime_(realtime) {}
  ThrustInput(const Context& ctx, vehicle::ThrusterInterface& thrust)
      : ThrustInput(thrust, !ctx.lockstep()) {}

  /// One received command of this vehicle: counted for its writer (on the monotonic clock),
  /// checked at `guard_now_ns` (realtime: replaced by the sample's reception time when it has
  /// one) and, when accepted, fed to the contract at `contract_now_ns`. A rejection is logged
  /// at most once per reason per second. Nothing allocates per command once every writer
  /// has been seen.
  guard::Verdict offer(const msg::ThrustCommand& m, const dds::SampleMeta& meta, Nanos guard_now_ns,
                       Nanos contract_now_ns, spdlog::logger& log) {
    ++received_;
    by_writer_.add(meta.writer, mono_ns());
    const stack::ThrustSample c = dds::from_msg(m);
    const Nanos now = realtime_ ? realtime_guard_now(meta, guard_now_ns) : guard_now_ns;
    const guard::Verdict v = thrust_.offer(c, guard::WriterId{meta.writer}, now, contract_now_ns);
    if (thrust_.intake().should_log(v, wall_ns()))
      log.warn("rejected thrust command seq {} (step {}): {} ({}; {} more since the last line)",
               c.seq, c.state_step_k, guard::to_string(v.reason), v.detail,
               thrust_.intake().suppressed(v.reason));
    return v;
  }

  /// Commands received (accepted or not) and rejected.
  std::uint64_t received() const noexcept { return received_; }
  std::uint64_t rejected() const noexcept { return thrust_.intake().counters().total(); }
  const dds::WriterStats& by_writer() const noexcept { return by_writer_; }

  /// rejected_inputs."uuv/thrust_command" (every reason, 0 included) and commands_by_writer.
  void report(Report& rep) const {
    rep.input(kTopic);
    const guard::Counters& rej = thrust_.intake().counters();
    for (std::size_t i = 0; i < guard::kReasonCount; ++i) {
      const auto r = static_cast<guard::Reason>(i);
      rep.rejected(kTopic, guard::to_string(r), rej.count(r));
    }
    rep["commands_by_writer"] = by_writer_.to_json();
  }

 private:
  vehicle::ThrusterInterface& thrust_;
  bool realtime_;
  std::uint64_t received_ = 0;
  dds::WriterStats by_writer_;
};

/// --arm, --arm-delay, --command-watchdog: the one set of arming options of every thrust
/// consumer (the thruster driver and the plant simulator), with the same help and defaults.
inline void add_arming_options(CLI::App& app, vehicle::ArmingOptions& a) {
  app.add_flag("--arm", a.arm,
               "arm after --arm-delay s of neutral output (default: never arm, output stays "
               "neutral)");
  app.add_option("--arm-delay", a.arm_delay_s,
                 "neutral output before arming [s] (lockstep simulator: simulated time)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--command-watchdog", a.command_watchdog_ms,
                 "neutral output when the last accepted command is older than this [ms] "
                 "(default: realtime deadline + 2 periods, so a hot-standby handover never "
                 "passes through neutral; lockstep one deadline of simulated time in the "
                 "simulator, max(deadline, 1 s) of wall time in the driver)")
      ->check(CLI::PositiveNumber);
}

/// The contract timing of this service on `clock` (vehicle::command_watchdog_ns's rule).
inline vehicle::ContractTiming contract_timing(const Context& ctx, vehicle::ContractClock clock) {
  vehicle::ContractTiming t;
  t.lockstep = ctx.clock == Clock::Lockstep;
  t.period_ns = ctx.period_ns;
  t.deadline_ns = ctx.deadline_ns();
  t.clock = clock;
  return t;
}

}  // namespace uuv::service
