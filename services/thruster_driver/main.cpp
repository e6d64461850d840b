// uuv_thruster_driver — the vehicle's thrust interface (docs/services.md).
//
// Subscribes uuv/thrust_command (service::periodic_endpoint: the periodic class and deadline
// rule), runs every command through vehicle::ThrusterInterface — the trust boundary
// (uuv::guard::CommandGuard; rejected commands are counted, logged rate limited and never
// refresh the watchdog), the thruster contract (lifecycle disarmed / arming / neutral /
// active, --arm / --arm-delay, command watchdog, ONE clamp: vehicle limits then allocation
// saturation) — outputs one sample per control tick to a backend and publishes
// uuv/thruster_status at 10 Hz and at once on every change. The plant simulator runs the same
// interface (vehicle::SimVehicle), so swapping one for the other is one launch-file service.
//
// Clocks: its own timer (service::Rate at --rate); the contract (arm delay, watchdog) on the
// monotonic clock, also in lockstep; status and output stamped with the wall clock; the guard
// on the wall clock at the DDS reception time, lockstep on the stack clock as far as the
// driver sees it (it reads no state): the stamp of the latest ACCEPTED command (the first
// command is judged at its own stamp), so a command from the future is rejected and never
// moves that clock. The contract's parameters come from vehicle::contract_params, as the
// simulator's do: the same --arm / --arm-delay / --command-watchdog with the same rule.
//
// Backends (backend.hpp, driver_options.hpp): log (default; CSV --output), serial ($PWM to an
// ESC bridge), pca9685 (I2C); the PWM backends need --driver-config (thruster table,
// allocation, thrust curve: the neutral pulse on every channel whenever the output is
// neutral). A backend that cannot open its device exits 1; bad options or --driver-config
// exit 2 with the option or FILE:LINE: KEY: message.
//
// Report (--report, service::Report): ticks, commands (accepted), neutral_events, armed,
// saturated_ticks, backend_errors, backend, overruns, deadline_missed_requested/offered,
// rejected_inputs.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <vector>

#include "driver_options.hpp"
#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/runtime.hpp"
#include "uuv/service/thrust_input.hpp"
#include "uuv/vehicle/command_intake.hpp"

namespace uuv::driver {
namespace {

using service::mono_ns;
using stack::Nanos;

/// The contract on the monotonic clock, also in lockstep: real thrusters live in wall time.
vehicle::ContractParams contract_params(const service::Context& ctx, const Options& o,
                                        const std::optional<DriverConfig>& cfg) {
  return vehicle::contract_params(ctx.vehicle.limits.low_n, ctx.vehicle.limits.high_n, o.arming,
                                  service::contract_timing(ctx, vehicle::ContractClock::kWall),
                                  cfg ? cfg->thrusters : std::vector<vehicle::ThrusterSpec>{});
}

void log_config(const service::Context& ctx, const Options& o, const DriverConfig& cfg) {
  const vehicle::HeaveRange hr = vehicle::heave_range(cfg.thrusters);
  const vehicle::ThrustCurve curve(cfg.curve);
  const core::ThrustLimits lim = ctx.vehicle.limits;
  ctx.log->info(
      "{} thruster(s) from {}: heave capacity [{:.4g}, {:.4g}] N, pulses [{:.0f}, "
      "{:.0f}] us, neutral {:.0f} us",
      cfg.thrusters.size(), o.driver_config, hr.min_n, hr.max_n, curve.min_pulse_us(),
      curve.max_pulse_us(), curve.neutral_us());
  if (hr.max_n < lim.high_n || hr.min_n > lim.low_n) {
    ctx.log->warn(
        "the thrusters cannot deliver the vehicle limits [{:.4g}, {:.4g}] N: commands "
        "beyond [{:.4g}, {:.4g}] N are saturated by the allocation",
        lim.low_n, lim.high_n, hr.min_n, hr.max_n);
  }
}

int run_driver(service::Context& ctx, const Options& o) {
  std::optional<DriverConfig> cfg;
  std::unique_ptr<ThrusterBackend> backend;
  try {
    if (!o.driver_config.empty()) cfg = load_driver_config(o.driver_config);
    backend = make_backend(o, cfg, ctx.log);
  } catch (const BackendUnavailable& e) {
    ctx.log->critical("{}", e.what());
    return 1;
  } catch (const std::runtime_error& e) {  // config::ConfigError, BadOptions
    std::fprintf(stderr, "%s: %s\n", ctx.name.c_str(), e.what());
    return 2;
  }
  service::Report report(ctx);
  dds::Participant part(service::participant_options(ctx));
  dds::Subscriber<msg::ThrustCommand> cmd_sub(part,
                                              service::periodic_endpoint(ctx, dds::Role::kReader));
  dds::Publisher<msg::ThrusterStatus> status_pub(
      part, service::status_endpoint(ctx));  // QoS class status
  report.count_requested(cmd_sub);
  report.count_offered(status_pub);
  const bool lockstep = ctx.clock == service::Clock::Lockstep;
  vehicle::ThrusterInterface thrust(contract_params(ctx, o, cfg), *backend, ctx.vehicle);
  const vehicle::ContractParams& cp = thrust.contract().params();
  ctx.log->info(
      "{} backend, {:.6g} Hz, {} clock, watchdog {:.1f} ms, limits [{:.6g}, {:.6g}] N, "
      "vehicle '{}' on domain {}",
      backend->name(), ctx.rate_hz, to_string(ctx.clock),
      1e-6 * static_cast<double>(cp.watchdog_ns), cp.limit_low_n, cp.limit_high_n, ctx.vehicle_id,
      ctx.domain_id);
  if (cfg) log_config(ctx, o, *cfg);
  if (o.arming.arm) {
    ctx.log->info("arming: neutral output for {:.3g} s, then armed", o.arming.arm_delay_s);
  } else {
    ctx.log->warn(
        "not armed: output stays neutral (0 N); start with --arm to apply thrust commands");
  }

  std::vector<msg::ThrustCommand> commands;
  std::vector<dds::SampleMeta> meta;
  commands.reserve(256);
  meta.reserve(256);
  service::ThrustInput cmd_in(ctx, thrust);  // trust boundary, commands_by_writer
  service::StackClock clock(ctx.clock);      // lockstep: moved by accepted command stamps only
  bool accepted_any = false;
  thrust.start(mono_ns());
  service::Rate rate(ctx.period_ns);
  do {
    commands.clear();
    meta.clear();
    cmd_sub.take_all(commands, meta);
    for (std::size_t i = 0; i < commands.size(); ++i) {
      const Nanos stamp = commands[i].stamp_ns();
      const Nanos now = !lockstep ? service::wall_ns() : accepted_any ? clock.now() : stamp;
      if (cmd_in.offer(commands[i], meta[i], now, mono_ns(), *ctx.log).ok && lockstep) {
        clock.on_state(stamp);
        accepted_any = true;
      }
    }
    stack::ThrusterStatusSample st;
    if (thrust.tick(mono_ns(), service::wall_ns(), st)) {
      status_pub.write(dds::to_msg(st, ctx.vehicle_id));
    }
    const vehicle::Event e = thrust.contract().event();
    if (const char* text = vehicle::event_text(e)) {
      ctx.log->log(vehicle::is_warning(e) ? spdlog::level::warn : spdlog::level::info, "{}", text);
    }
  } while (rate.sleep());

  backend->close();
  const vehicle::ContractCounters& n = thrust.contract().counters();
  const auto requested = cmd_sub.requested_deadline_missed();
  const auto offered = status_pub.offered_deadline_missed();
  report.stop_clock();
  report["ticks"] = n.ticks;
  report["commands"] = n.commands;
  report["neutral_events"] = n.neutral_events;
  report["overruns"] = rate.overruns();
  report["armed"] = thrust.contract().armed();
  report["saturated_ticks"] = n.saturated_ticks;
  report["backend_errors"] = backend->errors();
  report["backend"] = backend->name();
  cmd_in.report(report);
  report.write(ctx.report_file, *ctx.log);
  ctx.log->info(
      "summary: {} ticks, {} commands ({} rejected), neutral events {}, {}, overruns {}, "
      "deadline missed requested {} / offered {}",
      n.ticks, n.commands, cmd_in.rejected(), n.neutral_events,
      thrust.contract().armed() ? "armed" : "never armed", rate.overruns(), requested, offered);
  return 0;
}

}  // namespace
}  // namespace uuv::driver

int main(int argc, char** argv) {
  using namespace uuv;
  driver::Options o;
  return service::run(
      argc, argv, "thruster_driver", [&](CLI::App& app) { driver::add_options(app, o); },
      [&](service::Context& ctx) { return driver::run_driver(ctx, o); }, service::kReportOption);
}
